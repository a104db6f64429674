// gt-compact: isotropic compaction of a packing (or state) to a target mean stress by a servo
// on the cell's velocity gradient, until the stress error, the unbalanced-force ratio and the
// kinetic/elastic energy ratio are all under tolerance. With mode: fixed the cell stays put and
// the scene runs for a number of steps (small hand-made scenes: impacts, relaxations).
// Writes a state file (data_schema/state.yaml) with the contact history.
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

using namespace graintrace;

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-compact";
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
    dem::Simulation simulation(system, stages::simulation_options(params, context.threads));
    spdlog::info("{} particles, model {}, dt {:.4g} s ({:.3g} of the critical step), {} thread(s)",
                 system.particles.size(), contact::describe_law(system.law), simulation.time_step(),
                 simulation.time_step() / simulation.critical_time_step(), simulation.threads());

    if (mode == "servo") {
      stages::check_strain_per_step(params.real("max_strain_rate"), simulation.time_step(),
                                    "key 'max_strain_rate' = " + format_real(params.real("max_strain_rate")));
      stages::check_material_for_pressure(system, target, params.real("max_overlap_ratio"), "target_pressure");
    }
    dem::IsotropicServo servo({target, params.real("relaxation_time"), params.real("max_strain_rate")});
    if (mode == "servo") {
      simulation.set_controller(&servo);
    } else {
      system.cell.set_velocity_gradient(geom::Mat3::Zero());
    }
    const std::int64_t first_step = system.step;
    // Resume from a checkpoint of this very run; write one every checkpoint_minutes.
    stages::Checkpointer checkpoints(context.output, context.provenance, params.real("checkpoint_minutes"));
    if (context.resume) (void)checkpoints.resume(simulation, [](const io::Group&) {});
    auto maybe_checkpoint = [&] {
      if (checkpoints.due()) checkpoints.write(simulation, 0, [](const io::Group&) {});
    };
    stages::Progress progress("compact", mode == "servo" ? max_steps : params.integer("steps"));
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
      while (system.step - first_step < max_steps) {
        simulation.step(check_interval);
        maybe_checkpoint();
        d = dem::compute_diagnostics(system);
        const double error = std::abs(d.pressure - target) / target;
        // No percentage of max_steps: the run ends on convergence, so the line gives the distance
        // of each measure to its tolerance and an ETA extrapolated from them (or none).
        progress.update_converging(
            fmt::format("step {}, p {:.4g} Pa, e {:.4f}, Z {:.2f} (no rattlers)", system.step - first_step, d.pressure,
                        d.void_ratio, d.coordination_no_rattlers),
            {{"p error", error, params.real("pressure_tolerance")},
             {"unbalanced", d.unbalanced_force_ratio, params.real("unbalanced_tolerance")},
             {"Ek/Ee", d.kinetic_to_elastic, params.real("kinetic_tolerance")}});
        const bool load_bearing = d.rattler_count < static_cast<std::int64_t>(system.particles.size());
        if (load_bearing && error < params.real("pressure_tolerance") &&
            d.unbalanced_force_ratio < params.real("unbalanced_tolerance") &&
            d.kinetic_to_elastic < params.real("kinetic_tolerance")) {
          converged = true;
          break;
        }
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
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stages::write_state_file(context.output, system, system.cell.lattice(), "compact", context.provenance, wall);
    checkpoints.remove();
    stages::log_timing(simulation, system.particles.size(), system.step - first_step, wall);
  });
}
