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

/// Writes `system` as a state file (schema graintrace.state) atomically, with provenance.
void write_state_file(const std::filesystem::path& path, const dem::System& system, const geom::Mat3& reference_lattice,
                      const std::string& stage, const Provenance& provenance, double wall_seconds);

}  // namespace graintrace::stages
