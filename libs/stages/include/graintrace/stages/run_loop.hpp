// What a long simulation stage does around the kernel: progress with an ETA (from the fraction of
// a known amount of work, or extrapolated from convergence measures; a live line on a
// terminal, a log line every few percent or half minute otherwise), the LAMMPS-style timing
// breakdown at the end, and writing the final state file atomically.
#pragma once
#include <graintrace/core/app.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/io/h5.hpp>

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace graintrace::stages {

/// One convergence measure of a stage that runs until its measures are under tolerances
/// (gt-compact: pressure error, unbalanced-force ratio, kinetic/elastic energy).
struct Convergence {
  std::string name;  ///< as printed ("p error")
  double value;      ///< now
  double tolerance;  ///< converged when value < tolerance
};

/// The time left until every measure is under its tolerance, from the measures themselves.
/// A relaxing packing's measures decay like a power of the steps since the disturbance that
/// started the phase (a jam, a friction change), not exponentially: on the paper scene
/// kinetic/elastic energy falls as (n - n0)^-1.5 for 10^5 steps, where an exponential fit
/// underestimates the time left 2-5 times. So the log of each measure still above its
/// tolerance is fitted by least squares against log(n - n0) over the later half of the phase
/// (scale-free, so the fast early drop does not dominate) and extrapolated to the log of its
/// tolerance; the phase ends when the last one gets there. Steps are converted to seconds at
/// the rate measured over the same samples, so a change of machine load costs the estimate
/// only until the window has moved on. None while fewer than 5 samples are in the window, or
/// while a measure above its tolerance does not fall by at least 10 % over it (then no honest
/// estimate exists: e.g. the pressure error stays near 1 while the packing is a gas).
class ConvergenceEta {
 public:
  /// Starts a new phase at `step`: the measures restart their decay from here.
  void restart(std::int64_t step);
  /// Adds a sample at `step`, taken `seconds` after the start.
  void add(std::int64_t step, double seconds, const std::vector<Convergence>& measures);
  /// Steps left in the phase from the latest sample; nullopt when none can be given (see
  /// `why_none`): too few samples, a measure not falling, or a forecast end that moved by more
  /// than half the time left since the previous sample (an early fit still settling).
  [[nodiscard]] std::optional<double> steps_left() const;
  /// Wall seconds per step over the fit window (nullopt before two samples).
  [[nodiscard]] std::optional<double> seconds_per_step() const;
  /// The step at which the phase began (the last restart).
  [[nodiscard]] std::int64_t phase_start() const { return phase_start_; }
  /// Seconds left in the phase (steps_left at seconds_per_step).
  [[nodiscard]] std::optional<double> eta() const;
  /// Why eta() has no value ("" when it has one).
  [[nodiscard]] std::string why_none() const;

 private:
  struct Sample {
    std::int64_t step;
    double seconds;
    std::vector<Convergence> measures;
  };
  // Indices of the measures above tolerance that do not fall by 10 % over the window.
  [[nodiscard]] std::vector<std::size_t> stalled() const;
  // The fit's steps left from the latest sample, before the stability check.
  [[nodiscard]] std::optional<double> fitted_steps_left() const;
  std::int64_t phase_start_ = 0;
  std::deque<Sample> samples_;  ///< the later half of the phase
  /// The step at which the phase was forecast to end after the latest and the previous sample:
  /// an estimate is given only once two forecasts in a row agree (see steps_left).
  std::optional<double> end_now_, end_before_;
};

/// What follows the current phase of a converging stage, for its ETA (gt-compact's friction
/// search: more friction stages to come).
struct Outlook {
  std::optional<double> steps_after = 0.0;  ///< expected steps after this phase; nullopt: unknown
  double like_this_phase = 0.0;             ///< ... plus this many phases as long as this one
  std::string note;                         ///< what follows, or why it is unknown ("" for nothing)
  std::int64_t earliest_end = 0;            ///< the phase cannot end before this step
};

/// One settled stage of gt-compact's friction search: the void ratio it settled at and its steps.
struct FrictionStage {
  double void_ratio;
  std::int64_t steps;
};

/// What gt-compact's friction search has still to do after the stage in progress, for the
/// ETA. Under a lowered friction the packing first collapses, within a few thousand steps, to
/// nearly the void ratio it settles at, then relaxes slowly; so once a lowering has had its
/// response time, its drop so far (or the last completed lowering's, if larger: the drop per
/// lowering grows as the friction falls, 0.0059 then 0.0086 on the paper scene) gives the void
/// ratio one lowering removes, and the rounded number of such drops still between the void
/// ratio this stage will reach and target + tolerance gives the stages to come. Each is
/// forecast to take the mean steps of the completed lowerings (before one has completed: as
/// long as this one), the restored friction's re-equilibration its minimum, the response time.
/// While the law's friction settles (`settled` empty) there is no forecast: whether any
/// lowering is needed is known only once it has settled. `settled`: the stages so far, the
/// law's friction's first; `changed_at`: the step of the last friction change.
[[nodiscard]] Outlook friction_search_outlook(const std::vector<FrictionStage>& settled, bool reached,
                                              std::int64_t changed_at, double void_ratio, double target,
                                              double tolerance, std::int64_t step, std::int64_t response_steps);

/// The void ratio a friction stage is heading for, from its void ratio at 2 k + 1 equally
/// spaced checks (oldest first, k >= 1): a geometric decay e_n = e_inf + A r^n fitted to the
/// first, middle and last (Aitken's delta-squared: e_inf = e_last - d2 r / (1 - r), d1 and d2
/// the drops over the two halves, r = d2 / d1). A stage whose fall has stopped (d2 <= 0) is
/// heading for its last value; one whose fall is not slowing (d2 >= d1) for no value yet: -inf.
[[nodiscard]] double settling_void_ratio(const std::vector<double>& recent);

/// Steps left in the phase: the convergence forecast, but not before outlook.earliest_end.
[[nodiscard]] std::optional<double> phase_steps_left(const ConvergenceEta& convergence, const Outlook& outlook,
                                                     std::int64_t step);
/// Steps left in the stage: the phase's, outlook.steps_after, and outlook.like_this_phase
/// phases as long as this one (its steps so far plus its steps left); nullopt when either part
/// is unknown.
[[nodiscard]] std::optional<double> stage_steps_left(const ConvergenceEta& convergence, const Outlook& outlook,
                                                     std::int64_t step);

/// "p error 3.10e-02 > 1e-02 (3.1x)" or "Ek/Ee 5.00e-04 < 1e-03 met", one per measure, comma-separated.
[[nodiscard]] std::string describe_distances(const std::vector<Convergence>& measures);

class Progress {
 public:
  /// `total` units of work (steps or strain in any unit); 0 when unknown.
  Progress(std::string what, double total);
  /// Reports `done` units with a status text; prints only when due. The ETA is the work left at
  /// the rate since the first update (so a resumed run is not credited with the work before it).
  /// `finish_seconds`: what the stage still needs once the work is done (its final write).
  void update(double done, const std::string& status, double finish_seconds = 0.0);
  /// For a stage that stops on convergence, not after a known amount of work: the line shows
  /// `status`, the distance of each measure to its tolerance and the ETA (ConvergenceEta's
  /// estimate for this phase plus `outlook`'s further steps), or none and why; no percentage.
  void update_converging(std::int64_t step, const std::string& status, const std::vector<Convergence>& measures,
                         const Outlook& outlook = {});
  /// The convergence estimator (to start a phase).
  ConvergenceEta& convergence() { return convergence_; }

 private:
  void emit(const std::string& line, bool due);
  ConvergenceEta convergence_;
  bool printed_ = false;
  std::string what_;
  double total_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_line_;
  double last_fraction_ = 0;
  // The work done and the time at the first update: a resumed stage's rate counts only the
  // work done since it started.
  std::optional<std::pair<double, double>> first_;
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
/// Refuses an axial compression to -eps11 = `final_strain` (log strain from the start of the
/// loading) that would leave the cell's axial width below twice the neighbour cutoff (2 x
/// largest radius + skin): a cell too short in particles for that strain (key 'final_strain').
void check_cell_for_strain(const dem::Simulation& simulation, const dem::System& system, double final_strain);
/// Refuses a run estimated to need more than `max_steps` steps (key 'max_steps').
void check_step_budget(double expected_steps, std::int64_t max_steps, const std::string& what);

/// Writes `system` as a state file (schema graintrace.state) atomically, with provenance;
/// `extra` may add the stage's own groups to the root; wall and CPU seconds are the stage's
/// totals (stages::Checkpointer).
void write_state_file(const std::filesystem::path& path, const dem::System& system, const geom::Mat3& reference_lattice,
                      const std::string& stage, const Provenance& provenance, double wall_seconds, double cpu_seconds,
                      const std::function<void(const io::Group&)>& extra = {});

}  // namespace graintrace::stages
