#include "graintrace/stages/run_loop.hpp"

#include <graintrace/io/atomic.hpp>
#include <graintrace/io/provenance.hpp>
#include <graintrace/io/schema.hpp>
#include <graintrace/stages/state_io.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace graintrace::stages {

void check_material_for_pressure(const dem::System& system, double pressure, double max_overlap_ratio,
                                 const std::string& pressure_key) {
  const auto& radius = system.particles.radius;
  if (radius.empty()) return;
  double mean_radius = 0;
  for (double r : radius) mean_radius += r;
  mean_radius /= static_cast<double>(radius.size());
  const double d = 2 * mean_radius;
  const double force = std::numbers::pi * d * d * pressure / 2.7;  // mean normal force, N
  const double effective_radius = mean_radius / 2;
  // The model's normal force at an overlap, from its elastic energy (every model declares one).
  const auto normal_force = [&](double overlap) {
    return contact::dispatch_model(contact::find_model(system.law.model), [&]<class Model>(Model) {
      const auto constants = Model::prepare(system.law);
      auto energy = [&](double x) {
        const typename Model::template History<double> h{};
        return Model::elastic_energy(constants, h, x, effective_radius).normal;
      };
      return (energy(overlap * 1.001) - energy(overlap * 0.999)) / (0.002 * overlap);
    });
  };
  const double limit = max_overlap_ratio * mean_radius;
  if (normal_force(limit) >= force) return;
  // The overlap that carries the force, by bisection in log overlap (for the message).
  double lo = limit, hi = limit;
  while (normal_force(hi) < force && hi < 1e3 * mean_radius) hi *= 2;
  for (int k = 0; k < 60; ++k) {
    const double mid = std::sqrt(lo * hi);
    (normal_force(mid) < force ? lo : hi) = mid;
  }
  throw bad_input(fmt::format(
      "key 'shear_modulus' (model {}): the material is too soft for key '{}' = {:.4g} Pa: a dense packing needs a "
      "mean contact overlap of about {:.3g} of the radius to carry it, above key 'max_overlap_ratio' = {:.3g} "
      "(use a stiffer material or a lower pressure)",
      system.law.model, pressure_key, pressure, hi / mean_radius, max_overlap_ratio));
}

void check_strain_per_step(double rate, double time_step, const std::string& rate_source) {
  constexpr double k_limit = 1e-3;
  const double strain = std::abs(rate) * time_step;
  if (std::isfinite(strain) && strain <= k_limit) return;
  throw bad_input(fmt::format("{} gives an axial rate of {:.4g} s-1, which with key 'time_step' {:.4g} s strains the "
                              "cell by {:.3g} per step, above {:g} (lower the rate or the time step)",
                              rate_source, rate, time_step, strain, k_limit));
}

void check_cell_for_strain(const dem::Simulation& simulation, const dem::System& system, double final_strain) {
  const double width = system.cell.face_widths()[0] * std::exp(-final_strain);
  const double needed = 2.0 * simulation.neighbour_cutoff();
  if (width >= needed) return;
  const double largest = std::log(system.cell.face_widths()[0] / needed);
  throw bad_input(fmt::format(
      "key 'final_strain' = {:g}: the cell would be {:.3g} m long along the axis, less than twice the neighbour "
      "cutoff {:.3g} m (2 x largest radius + skin); this cell allows -eps11 up to {:.3g} (use more particles or a "
      "smaller final_strain)",
      final_strain, width, simulation.neighbour_cutoff(), largest));
}

void check_step_budget(double expected_steps, std::int64_t max_steps, const std::string& what) {
  if (std::isfinite(expected_steps) && expected_steps <= static_cast<double>(max_steps)) return;
  throw bad_input(fmt::format("{} needs about {:.3g} steps, more than key 'max_steps' = {} (raise max_steps if this "
                              "is meant, or check the rate, the time step and shear_modulus)",
                              what, expected_steps, max_steps));
}

Progress::Progress(std::string what, double total)
    : what_(std::move(what)), total_(total), terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_line_(start_) {}

void ConvergenceEta::restart(std::int64_t step) {
  phase_start_ = step;
  samples_.clear();
  end_now_.reset();
  end_before_.reset();
}

void ConvergenceEta::add(std::int64_t step, double seconds, const std::vector<Convergence>& measures) {
  if (step <= phase_start_) return;  // the sample that starts the phase carries no decay
  samples_.push_back({step, seconds, measures});
  // Keep the later half of the phase: the samples at least half-way from its start to now.
  const double half = 0.5 * static_cast<double>(step - phase_start_);
  while (!samples_.empty() && static_cast<double>(samples_.front().step - phase_start_) < half) samples_.pop_front();
  end_before_ = end_now_;
  const auto left = fitted_steps_left();
  end_now_ = left ? std::optional<double>(static_cast<double>(step) + *left) : std::nullopt;
}

namespace {

// A measure counts as converging when its fit falls by at least 10 % over the window: a
// saturated measure (the pressure error near 1 while the packing is still a gas) gives none.
constexpr double k_min_log_drop = 0.09531017980432486;  // ln 1.1
// Samples needed in the window (the later half of the phase) before an estimate: with fewer,
// the steep drop just after a jam reads as a shallow power law (4.8x too long on the
// quickstart scene with 3).
constexpr std::size_t k_min_samples = 5;

struct PowerFit {
  double slope;  ///< d ln(value) / d ln(n - n0)
  double span;   ///< ln(n - n0) over the window
};

// The fit of measure `m` by least squares; nullopt when it cannot be fitted (a value not
// positive or not finite, or all samples at one step).
template <class Samples>
std::optional<PowerFit> power_fit(const Samples& samples, std::size_t m, std::int64_t phase_start) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& sample : samples) {
    const auto& measures = sample.measures;
    if (m >= measures.size() || !(measures[m].value > 0) || !std::isfinite(measures[m].value)) return std::nullopt;
    const double x = std::log(static_cast<double>(sample.step - phase_start));
    const double y = std::log(measures[m].value);
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double denominator = n * sxx - sx * sx;
  if (!(denominator > 0)) return std::nullopt;
  const double span = std::log(static_cast<double>(samples.back().step - phase_start) /
                               static_cast<double>(samples.front().step - phase_start));
  return PowerFit{(n * sxy - sx * sy) / denominator, span};
}

}  // namespace

std::vector<std::size_t> ConvergenceEta::stalled() const {
  std::vector<std::size_t> out;
  for (std::size_t m = 0; m < samples_.back().measures.size(); ++m) {
    const Convergence& c = samples_.back().measures[m];
    if (c.value < c.tolerance) continue;
    const auto fit = power_fit(samples_, m, phase_start_);
    if (!fit || !(-fit->slope * fit->span >= k_min_log_drop)) out.push_back(m);
  }
  return out;
}

// Two forecasts in a row must agree: the end may move by at most this fraction of the time
// left. A true power law forecasts the same end at every sample; the fit over the first
// samples of a phase can move it several-fold (the paper scene's phase forecast of 179 s after
// one of 103 s, for 54 s real).
constexpr double k_max_end_shift = 0.5;

std::optional<double> ConvergenceEta::steps_left() const {
  const auto left = fitted_steps_left();
  if (!left || *left == 0.0) return left;
  if (!end_before_) return std::nullopt;
  if (std::abs(*end_now_ - *end_before_) > k_max_end_shift * *left) return std::nullopt;
  return left;
}

std::optional<double> ConvergenceEta::fitted_steps_left() const {
  if (samples_.size() < k_min_samples || !stalled().empty()) return std::nullopt;
  const Sample& now = samples_.back();
  const double elapsed = static_cast<double>(now.step - phase_start_);
  double latest = elapsed;
  for (std::size_t m = 0; m < now.measures.size(); ++m) {
    const Convergence& c = now.measures[m];
    if (c.value < c.tolerance) continue;
    const double slope = power_fit(samples_, m, phase_start_)->slope;
    latest = std::max(latest, elapsed * std::exp((std::log(c.tolerance) - std::log(c.value)) / slope));
  }
  return latest - elapsed;
}

std::optional<double> ConvergenceEta::seconds_per_step() const {
  if (samples_.size() < 2) return std::nullopt;
  const auto steps = static_cast<double>(samples_.back().step - samples_.front().step);
  return (samples_.back().seconds - samples_.front().seconds) / steps;
}

std::optional<double> ConvergenceEta::eta() const {
  const auto steps = steps_left();
  if (!steps) return std::nullopt;
  return *steps * *seconds_per_step();
}

std::string ConvergenceEta::why_none() const {
  if (eta()) return "";
  if (samples_.size() < k_min_samples)
    return fmt::format("{} of {} samples in this phase", samples_.size(), k_min_samples);
  if (fitted_steps_left()) {
    if (!end_before_) return "the first forecast of this phase, waiting for a second to confirm it";
    const double step = static_cast<double>(samples_.back().step);
    return fmt::format("the forecast end moved by {:.0f} % of the time left since the last sample",
                       100 * std::abs(*end_now_ - *end_before_) / std::max(*end_now_ - step, 1.0));
  }
  std::string names;
  for (std::size_t m : stalled()) names += (names.empty() ? "" : ", ") + samples_.back().measures[m].name;
  return fmt::format("{} not falling by 10 % over the last {} samples", names, samples_.size());
}

std::optional<double> phase_steps_left(const ConvergenceEta& convergence, const Outlook& outlook, std::int64_t step) {
  const auto left = convergence.steps_left();
  if (!left) return std::nullopt;
  return std::max(*left, static_cast<double>(outlook.earliest_end - step));
}

std::optional<double> stage_steps_left(const ConvergenceEta& convergence, const Outlook& outlook, std::int64_t step) {
  const auto phase = phase_steps_left(convergence, outlook, step);
  if (!phase || !outlook.steps_after) return std::nullopt;
  const double phase_length = static_cast<double>(step - convergence.phase_start()) + *phase;
  return *phase + *outlook.steps_after + outlook.like_this_phase * phase_length;
}

double settling_void_ratio(const std::vector<double>& recent) {
  if (recent.size() < 3 || recent.size() % 2 == 0)
    throw bad_input("settling_void_ratio: needs an odd number of void ratios, at least 3");
  const double first = recent.front(), middle = recent[recent.size() / 2], last = recent.back();
  const double d1 = first - middle, d2 = middle - last;
  if (!(d2 > 0)) return last;
  if (!(d2 < d1)) return -std::numeric_limits<double>::infinity();
  const double r = d2 / d1;
  return last - d2 * r / (1 - r);
}

Outlook friction_search_outlook(const std::vector<FrictionStage>& settled, bool reached, std::int64_t changed_at,
                                double void_ratio, double target, double tolerance, std::int64_t step,
                                std::int64_t response_steps) {
  Outlook out;
  out.earliest_end = changed_at + response_steps;
  if (reached) return out;  // the re-equilibration in progress is the last phase
  if (settled.empty() || step < out.earliest_end) {
    out.steps_after = std::nullopt;
    out.note = settled.empty()
                   ? fmt::format("friction lowerings if it settles above e {:.4f} (how many is known once one has "
                                 "responded)",
                                 target + tolerance)
                   : fmt::format("friction lowerings until e reaches {:.4f} (how many is known once this one has "
                                 "responded)",
                                 target);
    return out;
  }
  const double before = settled.back().void_ratio;
  double drop = before - void_ratio;
  if (settled.size() >= 2) drop = std::max(drop, settled[settled.size() - 2].void_ratio - before);
  if (!(drop > 0)) {
    out.steps_after = std::nullopt;
    out.note = fmt::format("friction lowerings until e reaches {:.4f} (this one has not densified the packing)", target);
    return out;
  }
  const double end_of_stage = std::min(void_ratio, before - drop);
  const double more = std::max(0.0, std::round((end_of_stage - target - tolerance) / drop));
  const auto response = static_cast<double>(response_steps);
  if (settled.size() >= 2) {
    double steps = 0;
    for (std::size_t k = 1; k < settled.size(); ++k) steps += static_cast<double>(settled[k].steps);
    out.steps_after = more * steps / static_cast<double>(settled.size() - 1) + response;
  } else {
    out.steps_after = response;
    out.like_this_phase = more;
  }
  out.note = fmt::format("{:.0f} more friction stage(s) (e falls about {:.2g} per lowering) and the re-equilibration",
                         more, drop);
  return out;
}

std::string describe_distances(const std::vector<Convergence>& measures) {
  std::string out;
  for (const auto& c : measures) {
    out += (out.empty() ? "" : ", ") +
           (c.value < c.tolerance ? fmt::format("{} {:.2e} < {:.0e} met", c.name, c.value, c.tolerance)
                                  : fmt::format("{} {:.2e} > {:.0e} ({:.3g}x)", c.name, c.value, c.tolerance,
                                                c.value / c.tolerance));
  }
  return out;
}

void Progress::emit(const std::string& line, bool due) {
  const auto now = std::chrono::steady_clock::now();
  const double since_line = std::chrono::duration<double>(now - last_line_).count();
  if (terminal_) {
    if (since_line < 0.5 && printed_) return;
    std::fprintf(stderr, "\r%s\033[K", line.c_str());
  } else {
    if (!due && since_line < 30.0 && printed_) return;
    spdlog::info("{}", line);
  }
  last_line_ = now;
  printed_ = true;
}

void Progress::update(double done, const std::string& status, double finish_seconds) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (!first_) first_ = {done, elapsed};
  const double fraction = total_ > 0 ? std::min(1.0, done / total_) : 0.0;
  std::string eta = "?";
  // The rate over this process's work, once there is enough of it to measure: 10 s and 1 % of
  // the total (over the first seconds a rate reads up to 3x high on a loaded machine).
  const double measured = elapsed - first_->second;
  const double rate = (done - first_->first) / measured;  // units per second
  if (fraction < 1 && measured >= 10 && done - first_->first >= 0.01 * total_ && rate > 0 && std::isfinite(rate))
    eta = fmt::format("{:.0f} s", (total_ - done) / rate + finish_seconds);
  const std::string line = fmt::format("{} {:5.1f}% | {} | elapsed {:.0f} s, ETA {}", what_, 100 * fraction, status, elapsed, eta);
  const bool due = fraction - last_fraction_ >= 0.05;
  if (due && !terminal_) last_fraction_ = fraction;
  emit(line, due);
}

void Progress::update_converging(std::int64_t step, const std::string& status, const std::vector<Convergence>& measures,
                                 const Outlook& outlook) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  convergence_.add(step, elapsed, measures);
  std::string eta_text;
  if (const auto left = phase_steps_left(convergence_, outlook, step)) {
    const double per_step = *convergence_.seconds_per_step();
    const double phase = *left * per_step;
    const std::string then = outlook.note.empty() ? "" : ", then " + outlook.note;
    const auto stage = stage_steps_left(convergence_, outlook, step);
    eta_text = stage ? fmt::format("ETA {:.0f} s (this phase {:.0f} s{}; extrapolated from the measures)",
                                   *stage * per_step, phase, then)
                     : fmt::format("no ETA for the stage: this phase {:.0f} s{}", phase, then);
  } else {
    eta_text = "no ETA (" + convergence_.why_none() + ")";
  }
  emit(fmt::format("{} | {} | {} | elapsed {:.0f} s, {}", what_, status, describe_distances(measures), elapsed, eta_text),
       false);
}

void log_timing(const dem::Simulation& simulation, std::size_t particles, std::int64_t steps, double wall_seconds,
                double output_seconds) {
  const auto& t = simulation.timing();
  const double kernel = t.neighbour + t.force + t.gather + t.integrate;
  const double other = std::max(0.0, wall_seconds - kernel - output_seconds);
  const double total = std::max(wall_seconds, 1e-12);
  auto row = [&](const char* name, double seconds) {
    spdlog::info("  {:<10} {:10.3f} s  {:5.1f} %", name, seconds, 100 * seconds / total);
  };
  if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
  spdlog::info("timing over {} steps of {} particles on {} thread(s): {:.3g} particle-steps/s, {} neighbour rebuilds",
               steps, particles, simulation.threads(),
               kernel > 0 ? static_cast<double>(steps) * static_cast<double>(particles) / wall_seconds : 0.0,
               simulation.rebuild_count());
  if (const dem::ThreadGovernor* g = simulation.thread_governor(); g != nullptr && g->trials() > 0) {
    const auto several = static_cast<double>(g->steps_on_several());
    const auto one = static_cast<double>(g->steps_on_one());
    std::string last;
    for (std::size_t k = 0; k < g->candidates().size(); ++k)
      last += fmt::format("{}{:.3g} ms on {}", k ? ", " : "", 1e3 * g->last_mean(k), g->candidates()[k]);
    spdlog::info("  threads: {:.1f} % of steps on more than 1, {:.1f} % on 1 (chosen by timing each count, {} "
                 "trial(s); last, per step: {})",
                 100 * several / std::max(1.0, several + one), 100 * one / std::max(1.0, several + one), g->trials(),
                 last);
  }
  row("neighbour", t.neighbour);
  row("force", t.force);
  row("gather", t.gather);
  row("integrate", t.integrate);
  row("output", output_seconds);
  row("other", other);
}

void write_state_file(const std::filesystem::path& path, const dem::System& system, const geom::Mat3& reference_lattice,
                      const std::string& stage, const Provenance& provenance, double wall_seconds, double cpu_seconds,
                      const std::function<void(const io::Group&)>& extra) {
  io::AtomicOutput output(path);
  {
    io::File file = io::File::create(output.temp_path());
    const io::Group root = file.root();
    io::stamp(root, io::schema("graintrace.state"), provenance.program, provenance.version);
    write_state(root, system, reference_lattice, stage);
    if (extra) extra(root);
    io::write_provenance(root, provenance, wall_seconds, cpu_seconds);
    file.close();
  }
  output.commit();
}

}  // namespace graintrace::stages
