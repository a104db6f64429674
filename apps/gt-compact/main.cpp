// gt-compact: isotropic compaction of a packing (or state) to a target mean stress by a servo
// on the cell's velocity gradient, until the stress error, the unbalanced-force ratio and the
// kinetic/elastic energy ratio are all under tolerance. With mode: fixed the cell stays put and
// the scene runs for a number of steps (small hand-made scenes: impacts, relaxations).
// Writes a state file (data_schema/state.yaml) with the contact history.
//
// With target_void_ratio the packing is made denser than it settles at the law's friction by
// the protocol of YADE's triaxial examples (friction lowered until the target porosity): the
// servo compacts at the law's friction; each time the packing settles at the target pressure
// with a void ratio above the target, the friction of the compaction is multiplied by
// friction_reduction and the packing, no longer in equilibrium, rearranges into a denser one
// under the same pressure; the moment its void ratio reaches the target, the law's friction is
// restored and the packing re-equilibrated. The search is monotone (the packing only gets
// denser) and one run; the friction it used is recorded in /compaction. A target the packing
// is already below at the law's friction, or above at min_compaction_friction, is out of reach
// (exit 3).
//
// A friction stage need not wait for full equilibrium to show where it ends (stage_forecast):
// once the pressure is on target and the void ratio's fall is slowing, the void ratio it is
// heading for is extrapolated from its last 2 k_respond + 1 checks as a geometric decay (Aitken's
// delta-squared, stages::settling_void_ratio), and a stage heading above target + tolerance is
// over at once; a stage heading for the target runs on until the void ratio reaches it or the
// packing settles, as without the forecast.
#include <graintrace/core/app.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/dem/diagnostics.hpp>
#include <graintrace/dem/servo.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/stages/checkpoint_io.hpp>
#include <graintrace/stages/run_loop.hpp>
#include <graintrace/stages/stage_params.hpp>
#include <graintrace/stages/state_io.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

using namespace graintrace;

namespace {
/// gt-compact's friction search (see the top of this file).
struct CompactionSearch {
  double friction;             ///< compaction friction in force
  bool reached;                ///< target reached (or none set): the law's friction is back
  double used_friction = 0;    ///< compaction friction at that moment
  std::int64_t changed_at = 0; ///< step of the last friction change
  /// Each settled friction stage: its void ratio and its steps (for the progress forecast).
  std::vector<stages::FrictionStage> settled;
  /// The void ratio at this stage's last checks, oldest first (the stage forecast's window).
  std::vector<double> recent;
};
}  // namespace

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-compact";
  // None of a loading stage's optional records (gt-triax's key 'records'): it reads only the state of its input.
  spec.params.reads({});
  spec.summary = "Isotropic compaction to a target mean stress (or a fixed-cell run of a small scene)";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  stages::declare_engine_params(spec.params);
  spec.params.string("mode", "servo", "servo: compact to target_pressure; fixed: hold the cell and run `steps` steps")
      .real("target_pressure", 100.0e3, "Pa", "mean stress to reach (paper: 100 kPa)", Range::positive(1e9))
      .real("pressure_tolerance", 0.01, "1", "stop when |p - target| / target is below this", Range::positive(1))
      .real("unbalanced_tolerance", 0.01, "1", "... and mean unbalanced force / mean contact force is below this", Range::positive())
      .real("kinetic_tolerance", 1.0e-3, "1", "... and kinetic / elastic energy is below this (paper, loading: < 0.03)",
            Range::positive())
      .real("relaxation_time", 2.0e-5, "s", "servo: time over which the stress error is removed", Range::positive())
      .real("max_strain_rate", 100.0, "s-1", "servo: bound on |L_ii| (fast while the packing is a gas)", Range::positive(1e4))
      .real("target_void_ratio", 0.0, "1",
            "void ratio to reach at target_pressure by lowering the compaction friction (0: none, compact at the "
            "law's friction; paper: 0.576 spheres, 0.706 clusters)",
            Range::closed(0, 10))
      .real("void_ratio_tolerance", 0.003, "1", "accepted |e - target_void_ratio| at the end", Range::positive(1))
      .real("friction_reduction", 0.8, "1",
            "factor on the compaction friction each time the packing settles above target_void_ratio",
            Range::open(0, 1))
      .boolean("stage_forecast", true,
               "end a friction stage as soon as the void ratio it is heading for (extrapolated from its last 10 "
               "checks) lies above target_void_ratio + void_ratio_tolerance (false: every stage waits for all "
               "tolerances)")
      .real("min_compaction_friction", 0.005, "1",
            "the lowest compaction friction tried before target_void_ratio is declared out of reach", Range::positive(1))
      .integer("check_interval", 2000, "", "steps between convergence checks and progress lines",
               Range::closed(1, std::numeric_limits<double>::infinity()))
      .integer("max_steps", 20000000, "", "give up (exit 3) after this many steps without converging",
               Range::closed(1, std::numeric_limits<double>::infinity()));
  return run_app(argc, argv, spec, [](AppContext& context) {
    const auto start = std::chrono::steady_clock::now();
    const Params& params = context.params;
    const std::string mode = params.string("mode");
    if (mode != "servo" && mode != "fixed") throw bad_input("key 'mode': expected servo or fixed, found '" + mode + "'");
    const double target = params.real("target_pressure");
    const auto check_interval = params.integer("check_interval");
    const auto max_steps = params.integer("max_steps");

    stages::Scene scene = stages::read_scene(context.inputs.front().string());
    dem::System& system = scene.system;
    stages::apply_contact_law(params, scene.law, context.inputs.front().string(), system);
    stages::seed_contacts(system, scene.contacts, scene.law);
    dem::Simulation simulation(system, stages::simulation_options(params, context.threads, context.adapt_threads));
    spdlog::info("{} particles, {}, dt {:.4g} s ({:.3g} of the critical step), {} thread(s)",
                 system.particles.size(), contact::describe_law(system.law), simulation.time_step(),
                 simulation.time_step() / simulation.critical_time_step(), simulation.threads());

    if (mode == "servo") {
      stages::check_strain_per_step(params.real("max_strain_rate"), simulation.time_step(),
                                    "key 'max_strain_rate' = " + format_real(params.real("max_strain_rate")));
      stages::check_material_for_pressure(system, target, params.real("max_overlap_ratio"), "target_pressure");
      // Frictionless and undamped, nothing dissipates: the packing rings for ever at the target
      // pressure (150 spheres: kinetic/elastic still 1.06 after 6.3e6 steps, bench/extremes).
      // Viscous contact damping under Kuhn's rule (damping_only_sticking) acts only on contacts
      // that do not slide, and at friction 0 every moving contact slides: no damping either
      // (150 spheres, normal damping 0.03: unbalanced 0.39 after 2e7 steps, bench/extremes).
      auto law_value = [&](const char* name) { return system.law.has(name) ? system.law.value(name) : 0.0; };
      const bool viscous = law_value("normal_damping_ratio") > 0 && law_value("damping_only_sticking") == 0;
      if (law_value("friction") == 0 && !viscous && law_value("body_damping_ratio") == 0 &&
          params.real("local_damping") == 0)
        throw bad_input(std::string("key 'friction' = 0 with keys 'body_damping_ratio' and 'local_damping' 0 and ") +
                        (law_value("normal_damping_ratio") > 0
                             ? "'normal_damping_ratio' acting only on sticking contacts (damping_only_sticking), which "
                               "a frictionless contact never is"
                             : "'normal_damping_ratio' 0") +
                        ": nothing dissipates energy, so the packing can never come to rest at target_pressure "
                        "(give body_damping_ratio or local_damping a value, or set damping_only_sticking: false)");
    }
    dem::IsotropicServo servo({target, params.real("relaxation_time"), params.real("max_strain_rate")});
    if (mode == "servo") {
      simulation.set_controller(&servo);
    } else {
      system.cell.set_velocity_gradient(geom::Mat3::Zero());
    }
    const std::int64_t first_step = system.step;
    // The friction search (target_void_ratio): the compaction friction in force and whether the
    // target has been reached (law friction restored). Both travel in checkpoints.
    const double target_e = params.real("target_void_ratio");
    const double law_friction = system.law.value("friction");
    CompactionSearch search{law_friction, target_e <= 0, law_friction, system.step, {}, {}};
    // Resume from a checkpoint of this very run; write one every checkpoint_minutes.
    stages::Checkpointer checkpoints(context.output, context.provenance, params.real("checkpoint_minutes"), start);
    if (context.resume)
      (void)checkpoints.resume(simulation, [&](const io::Group& records) {
        search.friction = records.real_attribute("compaction_friction");
        search.reached = records.integer_attribute("target_reached") != 0;
        search.used_friction = records.real_attribute("used_friction");
        search.changed_at = records.integer_attribute("friction_changed_at");
        if (records.has_attribute("recent_void_ratio"))
          search.recent = records.real_list_attribute("recent_void_ratio");
        if (records.has_attribute("settled_void_ratio")) {
          const auto e = records.real_list_attribute("settled_void_ratio");
          const auto n = records.real_list_attribute("settled_steps");
          for (std::size_t k = 0; k < e.size() && k < n.size(); ++k)
            search.settled.push_back({e[k], static_cast<std::int64_t>(n[k])});
        }
      });
    const std::int64_t resumed_step = system.step;  // the timing counts this process's steps only
    auto maybe_checkpoint = [&] {
      if (checkpoints.due())
        checkpoints.write(simulation, 0, [&](const io::Group& records) {
          records.set_attribute("compaction_friction", search.friction);
          records.set_attribute("target_reached", std::int64_t{search.reached ? 1 : 0});
          records.set_attribute("used_friction", search.used_friction);
          records.set_attribute("friction_changed_at", search.changed_at);
          std::vector<double> e, n;  // the settled stages, for the forecast after a resume
          for (const auto& f : search.settled) e.push_back(f.void_ratio), n.push_back(static_cast<double>(f.steps));
          records.set_attribute("settled_void_ratio", e);
          records.set_attribute("recent_void_ratio", search.recent);
          records.set_attribute("settled_steps", n);
        });
    };
    stages::Progress progress("compact", mode == "servo" ? max_steps : params.integer("steps"));
    progress.convergence().restart(search.changed_at);  // the friction stage in progress began there
    auto set_friction = [&](double mu) {
      system.law.values.at("friction") = mu;
      search.friction = mu;
      search.changed_at = system.step;
      search.recent.clear();
      progress.convergence().restart(system.step);
    };
    dem::Diagnostics d;
    bool converged = mode == "fixed";
    if (mode == "fixed") {
      for (std::int64_t done = system.step - first_step; done < params.integer("steps");) {
        const std::int64_t n = std::min(check_interval, params.integer("steps") - done);
        simulation.step(n);
        done += n;
        maybe_checkpoint();
        d = dem::compute_diagnostics(system);
        progress.update(done, fmt::format("p {:.4g} Pa, e {:.4f}, Z {:.2f}, Ek {:.3g} J", d.pressure, d.void_ratio,
                                          d.coordination_no_rattlers,
                                          d.translational_kinetic_energy + d.rotational_kinetic_energy));
      }
    } else {
      const double solid_volume = dem::compute_diagnostics(system).solid_volume;
      while (system.step - first_step < max_steps) {
        // Under a lowered friction the packing collapses into a denser one within a few thousand
        // steps: watch its void ratio (the cell volume: no force sums) every k_watch steps and
        // restore the law's friction the moment it reaches the target.
        constexpr std::int64_t k_watch = 50;
        for (std::int64_t done = 0; done < check_interval;) {
          const bool watching = !search.reached && search.friction < law_friction;
          const std::int64_t n = watching ? std::min(k_watch, check_interval - done) : check_interval - done;
          simulation.step(n);
          done += n;
          const double e = (system.cell.volume() - solid_volume) / solid_volume;
          if (watching && e <= target_e) {
            spdlog::info("void ratio {:.4f} reached the target {:.4f} at compaction friction {:.4g} (step {}); "
                         "friction {:.4g} restored, re-equilibrating",
                         e, target_e, search.friction, system.step - first_step, law_friction);
            search.used_friction = search.friction;
            set_friction(law_friction);
            search.reached = true;
          }
        }
        d = dem::compute_diagnostics(system);
        const double error = std::abs(d.pressure - target) / target;
        const bool load_bearing = d.rattler_count < static_cast<std::int64_t>(system.particles.size());
        constexpr std::int64_t k_respond = 5;
        constexpr std::size_t k_window = 2 * static_cast<std::size_t>(k_respond) + 1;  // checks the forecast fits
        search.recent.push_back(d.void_ratio);
        if (search.recent.size() > k_window) search.recent.erase(search.recent.begin());
        maybe_checkpoint();
        // No percentage of max_steps: the run ends on convergence, so the line gives the distance
        // of each measure to its tolerance and an ETA extrapolated from them (or none).
        // A packing far from carrying the target (a gas, or collapsing under a lowered friction)
        // starts the decay of its measures afresh.
        if (error > 0.5) progress.convergence().restart(system.step);
        progress.update_converging(
            system.step,
            fmt::format("step {}, p {:.4g} Pa, e {:.4f}, Z {:.2f} (no rattlers), friction {:.3g}",
                        system.step - first_step, d.pressure, d.void_ratio, d.coordination_no_rattlers,
                        search.friction),
            {{"p error", error, params.real("pressure_tolerance")},
             {"unbalanced", d.unbalanced_force_ratio, params.real("unbalanced_tolerance")},
             {"Ek/Ee", d.kinetic_to_elastic, params.real("kinetic_tolerance")}},
            stages::friction_search_outlook(search.settled, search.reached, search.changed_at, d.void_ratio,
                                            target_e, params.real("void_ratio_tolerance"), system.step,
                                            k_respond * check_interval));
        // A packing gets k_respond check intervals to respond to a lowered friction before it
        // counts as settled under it (in the first ones after the change it may not have moved).
        const bool responded = load_bearing && system.step - search.changed_at >= k_respond * check_interval &&
                               error < params.real("pressure_tolerance");
        // A stage of the search is over as soon as the void ratio it is heading for lies above the
        // target's tolerance. The last stage (the law's friction restored) waits for every tolerance.
        const bool settled = responded && d.unbalanced_force_ratio < params.real("unbalanced_tolerance") &&
                             d.kinetic_to_elastic < params.real("kinetic_tolerance");
        const double heading = responded && !search.reached && target_e > 0 && params.boolean("stage_forecast") &&
                                       search.recent.size() == k_window
                                   ? stages::settling_void_ratio(search.recent)
                                   : -std::numeric_limits<double>::infinity();
        const bool forecast = !settled && heading > target_e + params.real("void_ratio_tolerance");
        if (!settled && !forecast) continue;
        // Settled at the target pressure under the friction in force, or heading above the target there.
        search.settled.push_back({d.void_ratio, system.step - search.changed_at});
        if (search.reached) {
          converged = true;
          break;
        }
        if (d.void_ratio <= target_e + params.real("void_ratio_tolerance")) {
          search.used_friction = search.friction;
          search.reached = true;
          if (search.friction == law_friction) {
            converged = true;
            break;
          }
          spdlog::info("settled at void ratio {:.4f}, within tolerance of the target {:.4f}, at compaction friction "
                       "{:.4g} (step {}); friction {:.4g} restored, re-equilibrating",
                       d.void_ratio, target_e, search.friction, system.step - first_step, law_friction);
          set_friction(law_friction);
          continue;
        }
        if (search.friction * params.real("friction_reduction") < params.real("min_compaction_friction"))
          throw numerical_failure(fmt::format(
              "key 'target_void_ratio' = {:.4g} is out of reach: at compaction friction {:.3g} (key "
              "'min_compaction_friction' = {:.3g}) the packing {} void ratio {:.4f} under {:.4g} Pa",
              target_e, search.friction, params.real("min_compaction_friction"),
              settled ? "settles at" : "is heading for", settled ? d.void_ratio : heading, d.pressure));
        if (settled)
          spdlog::info("settled at void ratio {:.4f} > target {:.4f} with compaction friction {:.4g} (step {}); "
                       "lowering it to {:.4g}",
                       d.void_ratio, target_e, search.friction, system.step - first_step,
                       search.friction * params.real("friction_reduction"));
        else
          spdlog::info("heading for void ratio {:.4f} (now {:.4f}) > target {:.4f} + tolerance with compaction "
                       "friction {:.4g} (step {}); lowering it to {:.4g}",
                       heading, d.void_ratio, target_e, search.friction, system.step - first_step,
                       search.friction * params.real("friction_reduction"));
        set_friction(search.friction * params.real("friction_reduction"));
      }
    }
    if (!converged)
      throw numerical_failure("compaction did not converge in " + std::to_string(max_steps) + " steps: p " +
                              format_real(d.pressure) + " Pa, unbalanced ratio " + format_real(d.unbalanced_force_ratio) +
                              ", kinetic/elastic " + format_real(d.kinetic_to_elastic) + " (raise max_steps or relax the tolerances)");
    system.cell.set_velocity_gradient(geom::Mat3::Zero());
    simulation.rebuild();
    d = dem::compute_diagnostics(system);
    spdlog::info("reached p {:.5g} Pa, q {:.4g} Pa, void ratio {:.4f}, Z {:.3f} ({:.3f} without rattlers), "
                 "unbalanced {:.2e}, kinetic/elastic {:.2e} after {} steps",
                 d.pressure, d.deviator_stress, d.void_ratio, d.coordination, d.coordination_no_rattlers,
                 d.unbalanced_force_ratio, d.kinetic_to_elastic, system.step - first_step);
    if (target_e > 0 && std::abs(d.void_ratio - target_e) > params.real("void_ratio_tolerance"))
      throw numerical_failure(fmt::format(
          "key 'target_void_ratio' = {:.4g} is out of reach: the packing settles at void ratio {:.4f} (compaction "
          "friction {:.3g}, law friction {:.3g}), outside key 'void_ratio_tolerance' = {:.3g}{}",
          target_e, d.void_ratio, search.used_friction, law_friction,
          params.real("void_ratio_tolerance"),
          search.used_friction < law_friction ? " (it kept densifying after the friction was restored)"
                         : " (denser than the target at the law's friction: a looser target needs another protocol)"));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stages::write_state_file(context.output, system, system.cell.lattice(), "compact", context.provenance,
                             checkpoints.wall_seconds(), checkpoints.cpu_seconds(),
                             [&](const io::Group& root) {
                               const io::Group group = root.create_group("compaction");
                               group.set_attribute("target_void_ratio", target_e);
                               group.set_attribute("compaction_friction",
                                                   search.used_friction);
                               group.set_attribute("void_ratio", d.void_ratio);
                               group.set_attribute("coordination", d.coordination);
                               group.set_attribute("coordination_no_rattlers", d.coordination_no_rattlers);
                             });
    checkpoints.remove();
    stages::log_timing(simulation, system.particles.size(), system.step - resumed_step, wall);
  });
}
