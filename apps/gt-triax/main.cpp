// gt-triax: triaxial compression at constant mean stress (the paper's loading): L11 = -rate
// from a target inertial number (or a given rate), L22 = L33 from a servo holding p, up to a
// final axial strain. Records the diagnostics series, the contact journal and snapshots at
// listed strains, and writes the final state with them (data_schema/triax.yaml). With
// mode: fixed the cell is held and the scene runs for `steps` steps with the same records.
#include <graintrace/core/app.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/dem/diagnostics.hpp>
#include <graintrace/dem/servo.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/io/atomic.hpp>
#include <graintrace/io/provenance.hpp>
#include <graintrace/io/schema.hpp>
#include <graintrace/stages/checkpoint_io.hpp>
#include <graintrace/stages/run_loop.hpp>
#include <graintrace/stages/stage_params.hpp>
#include <graintrace/stages/state_io.hpp>
#include <graintrace/stages/tracks.hpp>
#include <graintrace/stages/triax_records.hpp>
#include <graintrace/report/loading.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

using namespace graintrace;

namespace {

constexpr double k_inf = std::numeric_limits<double>::infinity();

void write_servo_state(const io::Group& records, const dem::TriaxialServo& servo) {
  const auto& s = servo.state();
  const io::Group g = records.create_group("servo");
  g.set_attribute("primed", std::int64_t{s.primed ? 1 : 0});
  g.set_attribute("filtered_stress", std::vector<double>(s.filtered_stress.data(), s.filtered_stress.data() + 9));
  g.set_attribute("integral_rate", s.integral_rate);
  g.set_attribute("error_work", s.error_work);
  g.set_attribute("error_square_sum", s.error_square_sum);
  g.set_attribute("error_max", s.error_max);
  g.set_attribute("samples", s.samples);
}

void read_servo_state(const io::Group& records, dem::TriaxialServo& servo) {
  const io::Group g = records.open_group("servo");
  dem::TriaxialServo::State s;
  s.primed = g.integer_attribute("primed") != 0;
  const auto stress = g.real_list_attribute("filtered_stress");
  if (stress.size() != 9) throw bad_input("checkpoint: /records/servo/filtered_stress: expected 9 values");
  std::copy(stress.begin(), stress.end(), s.filtered_stress.data());
  s.integral_rate = g.real_attribute("integral_rate");
  s.error_work = g.real_attribute("error_work");
  s.error_square_sum = g.real_attribute("error_square_sum");
  s.error_max = g.real_attribute("error_max");
  s.samples = g.integer_attribute("samples");
  servo.set_state(s);
}

void log_quasi_static(const report::QuasiStatic& q, const Params& params, const dem::TriaxialServo& servo) {
  auto line = [](const char* what, double value, double bound) {
    spdlog::info("  {:<48} {:10.3e}  bound {:9.3e}  {}", what, value, bound, value < bound ? "pass" : "FAIL");
  };
  spdlog::info("quasi-static bounds over the loading:");
  line("max inertial number", q.inertial_number.value, params.real("bound_inertial_number"));
  line("max kinetic / elastic energy", q.kinetic_over_elastic.value, params.real("bound_kinetic_over_elastic"));
  line("max kinetic / frictional work per strain window", q.kinetic_over_friction_window.value,
       params.real("bound_kinetic_over_friction_work"));
  line("mean unbalanced-force ratio", q.unbalanced_mean, params.real("bound_unbalanced_force_ratio"));
  spdlog::info("servo: p error rms {:.3e}, max {:.3e} (relative, every step); pressure-error work {:.4g} J", servo.error_rms(),
               servo.state().error_max, servo.state().error_work);
}


}  // namespace

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-triax";
  // None of a loading stage's optional records (gt-triax's key 'records'): it reads only the state of its input.
  spec.params.reads({});
  spec.summary = "Triaxial compression at constant mean stress, with contact journal and snapshots";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  stages::declare_engine_params(spec.params);
  stages::declare_triaxial_loading_params(spec.params);
  spec.params.string("mode", "triaxial", "triaxial: constant-p compression; fixed: hold the cell for `steps` steps")
      .real("servo_filter_time", 1.0e-6, "s",
            "servo: low-pass time constant of the stress it acts on (half relaxation_time: the servo cannot act on "
            "faster flicker anyway; 0: none)",
            Range::non_negative())
      .real("servo_integral_time", 2.0e-5, "s",
            "servo: integral time constant that learns the dilatancy rate (10 x relaxation_time keeps the loop's damping "
            "ratio above 0.7, dem/servo.hpp; 0: proportional only)",
            Range::non_negative())
      .integer("strong_check_interval", 100, "", "steps between checks for strong/weak crossings (1: every step)",
               Range::closed(1, k_inf))
      .real_list("track_window", {0.01, 0.011}, "1", "-eps11 [begin, end]: contacts created in it are tracked", Range::non_negative(1))
      .integer("track_count", 20, "", "contact tracks kept: the longest-lived of those created in the window (0: off)",
               Range::non_negative())
      .integer("track_interval", 100, "", "steps between contact track samples", Range::closed(1, k_inf))
      .string_list("records", {"journal", "strong_crossings", "tracks", "snapshots"},
                   "what is recorded beside the final state, /series and /quasi_static: journal (every contact "
                   "creation and extinction), strong_crossings (the journal's strong/weak crossings), tracks (contact "
                   "tracks), snapshots (the snapshot pairs). gt-run asks for what the stages reading this output read; "
                   "run by hand: all")
      .choices({"journal", "strong_crossings", "tracks", "snapshots"})
      .records();
  return run_app(argc, argv, spec, [](AppContext& context) {
    const auto start = std::chrono::steady_clock::now();
    const Params& params = context.params;
    const std::string mode = params.string("mode");
    if (mode != "triaxial" && mode != "fixed") throw bad_input("key 'mode': expected triaxial or fixed, found '" + mode + "'");
    const double target = params.real("target_pressure");
    const double final_strain = params.real("final_strain");
    const auto series_interval = params.integer("series_interval");
    const double increment = params.real("snapshot_increment");
    // Single-key ranges are declared with the parameters (checked in --check and by the driver).
    std::vector<double> snapshot_strains = params.real_list("snapshot_strains");
    std::sort(snapshot_strains.begin(), snapshot_strains.end());
    const std::vector<std::string>& records = params.string_list("records");
    auto recorded = [&](const char* name) { return std::find(records.begin(), records.end(), name) != records.end(); };
    std::string record_list;  // as the output's attribute /records: names, space-separated
    for (const auto& r : records) record_list += (record_list.empty() ? "" : " ") + r;
    const bool record_journal = recorded("journal");
    const bool record_crossings = recorded("strong_crossings");
    if (record_crossings && !record_journal)
      throw bad_input(params.source() + ": key 'records': strong_crossings are rows of the journal; add journal or drop "
                      "strong_crossings");
    if (!recorded("snapshots")) snapshot_strains.clear();

    stages::Scene scene = stages::read_scene(context.inputs.front().string());
    if (scene.kind == "graintrace.packing")
      throw bad_input(context.inputs.front().string() + ": attribute /schema is graintrace.packing; gt-triax loads a "
                      "compacted state (run gt-compact first)");
    dem::System& system = scene.system;
    stages::apply_contact_law(params, scene.law, context.inputs.front().string(), system);
    stages::seed_contacts(system, scene.contacts, scene.law);
    const geom::Mat3 reference = system.cell.lattice();  // strains count from the start of this loading
    dem::SimulationOptions simulation_options = stages::simulation_options(params, context.threads, context.adapt_threads);
    simulation_options.strong_events = record_crossings;
    dem::Simulation simulation(system, simulation_options);
    simulation.refresh();

    const double d50 = dem::mass_median_diameter(system.particles);
    double rate = params.real("axial_strain_rate");
    std::string rate_source = "key 'axial_strain_rate' = " + format_real(rate);
    if (rate == 0) {
      // The paper's I (dem::inertial_number) at the target pressure, with the shear rate
      // |eps_dot_11 - eps_dot_33| estimated as 1.5 |eps_dot_11| (volume held: eps_dot_33 =
      // -eps_dot_11 / 2); the series logs I with the cell's actual |L11 - L33|.
      rate = params.real("inertial_number") / dem::inertial_number(1.0, target, d50, system.density) / 1.5;
      rate_source = fmt::format("key 'inertial_number' = {} (at target_pressure {:.4g} Pa, D50 {:.4g} m)",
                                format_real(params.real("inertial_number")), target, d50);
    }
    if (!(rate > 0)) throw bad_input(rate_source + " gives no axial rate (" + format_real(rate) + " s-1)");
    if (mode == "triaxial") {
      stages::check_strain_per_step(rate, simulation.time_step(), rate_source);
      stages::check_material_for_pressure(system, target, params.real("max_overlap_ratio"), "target_pressure");
    }
    dem::TriaxialServo servo({-rate, target, params.real("relaxation_time"), params.real("max_lateral_rate"), true,
                              params.real("servo_filter_time"), params.real("servo_integral_time")});
    if (mode == "triaxial") simulation.set_controller(&servo);
    else system.cell.set_velocity_gradient(geom::Mat3::Zero());

    stages::Series series(series_interval);
    const auto strong_check = params.integer("strong_check_interval");
    // Without strong_crossings the journal holds creations and extinctions only (interval 0).
    stages::Journal journal(system, reference, params.real("strong_force_ratio"), record_crossings ? strong_check : 0);
    stages::Snapshots snapshots;
    const std::vector<double> track_window = params.real_list("track_window");
    if (track_window.size() != 2) throw bad_input("key 'track_window': expected [begin, end]");
    const std::int64_t track_count = recorded("tracks") ? params.integer("track_count") : 0;
    if (!system.shapes.spheres_only() && track_count > 0)
      throw bad_input(params.source() + ": key 'track_count': contact tracks follow sphere contacts only so far; "
                      "set track_count: 0 (or leave tracks out of key 'records') for a scene of sphere clusters");
    stages::Tracks tracks(system, {track_window[0], track_window[1]}, track_count, params.integer("track_interval"));
    if (record_journal) simulation.set_observer(&journal);
    const double expected_steps = final_strain / rate / simulation.time_step();
    if (mode == "triaxial")
      stages::check_step_budget(expected_steps,
                                params.integer("max_steps"),
                                fmt::format("the loading to -eps11 = {} at {:.4g} s-1 with time step {:.4g} s", final_strain,
                                            rate, simulation.time_step()));
    if (mode == "triaxial") stages::check_cell_for_strain(simulation, system, final_strain);
    spdlog::info("{} particles, D50 {:.4g} m, axial rate {:.4g} s-1, dt {:.4g} s: about {:.3g} steps to -eps11 = {}",
                 system.particles.size(), d50, rate, simulation.time_step(), expected_steps, final_strain);

    // Snapshot schedule: pairs (s, s + increment) named "<k>a", "<k>b".
    struct Due {
      double strain;
      std::string name;
    };
    std::vector<Due> due;
    for (std::size_t k = 0; k < snapshot_strains.size(); ++k)
      if (snapshot_strains[k] + increment <= final_strain || mode == "fixed") {
        due.push_back({snapshot_strains[k], std::to_string(k) + "a"});
        due.push_back({snapshot_strains[k] + increment, std::to_string(k) + "b"});
      }
    std::size_t next_due = 0;
    double output_seconds = 0;

    // Resume from a checkpoint of this very run (same program, parameters and inputs).
    stages::Checkpointer checkpoints(context.output, context.provenance, params.real("checkpoint_minutes"), start);
    const std::int64_t first_step = system.step;
    if (const auto next = !context.resume ? std::nullopt : checkpoints.resume(simulation, [&](const io::Group& records) {
          series.read(records);
          if (record_journal) journal.read(records);
          snapshots.read(records);
          tracks.read_checkpoint(records);
          read_servo_state(records, servo);
        }))
      next_due = static_cast<std::size_t>(*next);
    // The last checkpoint's write time: it holds the records the output will (series, journal,
    // snapshots, tracks), so it is the progress line's estimate of the final write.
    double checkpoint_seconds = 0.0;
    auto write_checkpoint = [&] {
      const auto t0 = std::chrono::steady_clock::now();
      checkpoints.write(simulation, static_cast<std::int64_t>(next_due), [&](const io::Group& records) {
        series.write(records);
        if (record_journal) journal.write(records);
        snapshots.write(records);
        tracks.write_checkpoint(records);
        write_servo_state(records, servo);
      });
      checkpoint_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      output_seconds += checkpoint_seconds;
    };

    stages::Progress progress("triax", mode == "fixed" ? static_cast<double>(params.integer("steps")) : final_strain);
    auto axial = [&] { return -stages::log_strain(system.cell, reference)[0]; };
    // q/p with q = sigma11 - (sigma22 + sigma33) / 2 and p = trace / 3 (as dem::Diagnostics).
    auto stress_ratio = [](const geom::Mat3& sigma) {
      const double p = sigma.trace() / 3;
      return p != 0 ? (sigma(0, 0) - 0.5 * (sigma(1, 1) + sigma(2, 2))) / p : std::nan("");
    };
    auto record = [&](bool series_row) {
      const auto t0 = std::chrono::steady_clock::now();
      if (series_row)
        series.add(dem::compute_diagnostics(system), stages::log_strain(system.cell, reference),
                   servo.state().error_work);
      while (mode == "triaxial" && next_due < due.size() && axial() >= due[next_due].strain) {
        snapshots.take(due[next_due].name, system, -axial());
        ++next_due;
      }
      output_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    if (system.step == first_step) {
      record(true);
      if (tracks.enabled()) tracks.update(axial());
    }
    const auto fixed_steps = params.integer("steps");
    const std::int64_t resumed_step = system.step;  // the rate counts this process's steps only
    while (mode == "triaxial" ? axial() < final_strain : system.step - first_step < fixed_steps) {
      simulation.step(1);
      const bool checked = (system.step - first_step) % strong_check == 0;
      if (checked && record_journal) journal.check();
      const bool series_row = (system.step - first_step) % series_interval == 0;
      if (series_row || (next_due < due.size() && axial() >= due[next_due].strain)) record(series_row);
      if (tracks.enabled() && (system.step - first_step) % tracks.interval() == 0) tracks.update(axial());
      // Checkpoints only right after a strong/weak check, so no crossing is pending in them.
      if (checked && checkpoints.due()) write_checkpoint();
      if (series_row) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress.update(mode == "fixed" ? static_cast<double>(system.step - first_step) : axial(),
                        fmt::format("-eps11 {:.4f}, p {:.4g} Pa, q/p {:.4f}, confinement error {:+.2e}, {:.3g} steps/s",
                                    axial(), simulation.stress().trace() / 3, stress_ratio(simulation.stress()),
                                    servo.relative_error(),
                                    static_cast<double>(system.step - resumed_step) / std::max(elapsed, 1e-9)),
                        checkpoint_seconds);
      }
    }
    if ((system.step - first_step) % series_interval != 0) record(true);
    if (tracks.enabled() && (system.step - first_step) % tracks.interval() != 0) tracks.update(axial());
    if (mode == "fixed")
      for (; next_due < due.size(); ++next_due) snapshots.take(due[next_due].name, system, -axial());
    system.cell.set_velocity_gradient(geom::Mat3::Zero());

    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto t0 = std::chrono::steady_clock::now();
    report::QuasiStatic quasi_static;
    io::AtomicOutput output(context.output);
    {
      io::File file = io::File::create(output.temp_path());
      const io::Group root = file.root();
      io::stamp(root, io::schema("graintrace.triax"), context.provenance.program, context.provenance.version);
      stages::write_state(root, system, reference, "triax");
      root.set_attribute("records", record_list);
      series.write(root);
      if (record_journal) journal.write(root);
      snapshots.write(root);
      tracks.write(root);
      quasi_static = report::write_quasi_static(root, params, servo.error_rms(), servo.state().error_max,
                                                 servo.state().error_work);
      io::write_provenance(root, context.provenance, checkpoints.wall_seconds(), checkpoints.cpu_seconds());
      file.close();
    }
    output.commit();
    checkpoints.remove();
    output_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto d = dem::compute_diagnostics(system);
    spdlog::info("reached -eps11 {:.4f}: p {:.5g} Pa, q/p {:.4f}, void ratio {:.4f}; {} journal events, {} snapshots "
                 "(records: {})",
                 axial(), d.pressure, d.deviator_stress / d.pressure, d.void_ratio, journal.size(), snapshots.size(),
                 record_list.empty() ? std::string("none") : record_list);
    log_quasi_static(quasi_static, params, servo);
    stages::log_timing(simulation, system.particles.size(), system.step - resumed_step, wall + output_seconds,
                       output_seconds);
  });
}
