// What a long simulation stage does around the kernel: progress with an ETA (a live line on a
// terminal, a log line every few percent or half minute otherwise), the LAMMPS-style timing
// breakdown at the end, and writing the final state file atomically.
#pragma once
#include <graintrace/core/app.hpp>
#include <graintrace/dem/simulation.hpp>

#include <chrono>
#include <filesystem>
#include <string>

namespace graintrace::stages {

class Progress {
 public:
  /// `total` units of work (steps or strain in any unit); 0 when unknown.
  Progress(std::string what, double total);
  /// Reports `done` units with a status text; prints only when due.
  void update(double done, const std::string& status);

 private:
  std::string what_;
  double total_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_line_;
  double last_fraction_ = 0;
};

/// Logs the kernel's time split (neighbour, force, gather, integrate, other) and throughput.
void log_timing(const dem::Simulation& simulation, std::size_t particles, std::int64_t steps, double wall_seconds,
                double output_seconds = 0);

/// Feasibility checks made before the first step, so a loading the kernel cannot follow is
/// refused (exit 2) with the keys that cause it, instead of failing or hanging later.
/// Refuses a material too soft for `pressure`: the mean contact overlap a dense packing needs
/// to carry it (f = pi d^2 p / (phi Z), phi Z = 2.7, d the mean diameter) beyond
/// `max_overlap_ratio` of the radius. `pressure_key` names the pressure in the message.
void check_material_for_pressure(const dem::System& system, double pressure, double max_overlap_ratio,
                                 const std::string& pressure_key);
/// Refuses a cell strain per step (rate x time step) above 1e-3; `rate_source` says where the
/// rate came from ("key 'inertial_number' = 0.1").
void check_strain_per_step(double rate, double time_step, const std::string& rate_source);
/// Refuses a run estimated to need more than `max_steps` steps (key 'max_steps').
void check_step_budget(double expected_steps, std::int64_t max_steps, const std::string& what);

/// Writes `system` as a state file (schema graintrace.state) atomically, with provenance.
void write_state_file(const std::filesystem::path& path, const dem::System& system, const geom::Mat3& reference_lattice,
                      const std::string& stage, const Provenance& provenance, double wall_seconds);

}  // namespace graintrace::stages
