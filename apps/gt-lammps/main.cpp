// gt-lammps: gt-triax's loading (constant axial rate, lateral stress held at the target mean
// stress) run by LAMMPS as an MPI job, `mpirun -np N lmp`, and its outputs converted into a
// graintrace.triax file that gt-journal, gt-kinematics, gt-graph and gt-report read unchanged.
//
// The LAMMPS run (written to OUTPUT.lammps/in.gt-lammps, kept with keep_lammps_files):
// - pair_style hybrid/overlay granular + tracker: granular with hertz/material (E = 2G(1+nu);
//   contact damping as damping tsuji, see map_contact_damping) and tangential
//   mindlin_rescale/force (k_t = 8 G* a from E and nu, Coulomb mu):
//   graintrace's hertz_mindlin; tracker for fix pair/tracker (this LAMMPS, 29 Sep 2021, records
//   contacts only through pair style tracker).
// - The same dt and skin as gt-triax (taken from graintrace's kernel on the input); fix
//   nve/sphere (velocity Verlet).
// - The cell: fix deform x/y/z variable ... remap v, so velocities are total velocities and
//   ghost atoms across the periodic boundary carry the box rate: the relative velocity of a
//   pair then includes L (image shift), as ours does. The axial length follows H += dt L11 H
//   with L11 = -rate, as our cell; the lateral lengths follow the same rule with L22 = L33 from
//   a proportional servo on LAMMPS's own pressure tensor (equal-style variables; see
//   lateral_rate below). The box rate given at the end of step n is L H_{n+1}, the rate of the
//   box that step n+1 runs in (ours: L and the offsets of H_{n+1}); L H_n would lag one step.
//   fix deform's variable style sets no box rate before the end of the first step (0 there):
//   in step 1 only, contacts through the periodic boundary miss L (image shift) in their
//   tangential increment. No input avoids it in this LAMMPS (docs/lammps.md, "How it was
//   checked"). fix press/berendsen was not used: it dilates positions without the
//   velocity remap, so pair granular would see no lateral affine relative velocity.
// - LAMMPS integrates total velocities u = v' + L (x - c) (c the box centre), we integrate the
//   fluctuation v' (x' = v' + L x, v'' = F/m). Their equations differ by m L u; fix addforce adds
//   it, so both integrate the same motion while L is constant (a change of the lateral rate is
//   felt by LAMMPS's particles through the periodic images, by ours at once: stated below).
// - LAMMPS changes the box at the end of a step, after the forces: its box is set one step ahead
//   (box of step n = our H_{n+1}), so both evaluate step n's forces with our H_n; the extra
//   half kick this gives the first step is taken out of the initial velocities.
// Outputs: thermo (series), fix pair/tracker (journal: creation and break of every contact;
// contacts still touching at the end are flushed into it by separating all particles after the
// run), per-atom dumps (positions, velocities, spins at snapshot and final steps), compute
// property/local (the touching pairs there), fix ave/atom (each snapshot pair's rotation).
#include <graintrace/core/app.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/dem/diagnostics.hpp>
#include <graintrace/dem/simulation.hpp>
#include <graintrace/io/atomic.hpp>
#include <graintrace/io/provenance.hpp>
#include <graintrace/io/schema.hpp>
#include <graintrace/report/loading.hpp>
#include <graintrace/stages/run_loop.hpp>
#include <graintrace/stages/stage_params.hpp>
#include <graintrace/stages/state_io.hpp>
#include <graintrace/stages/triax_records.hpp>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "lammps_files.hpp"

using namespace graintrace;
namespace fs = std::filesystem;

namespace {

constexpr double k_inf = std::numeric_limits<double>::infinity();
constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) { return fmt::format("{:.17g}", v); }

/// What a LAMMPS-made file does not hold, or holds differently from gt-triax's (written into
/// /lammps/differences and logged; data_schema/triax.yaml says the same).
const std::vector<std::string> k_differences = {
    "no strong/weak crossings in /journal (kinds 2 and 3): fix pair/tracker records only contact creation and break",
    "/journal normal_force and mean_normal_force are 0 for every event: pair/tracker does not record forces",
    "no /tracks: single contact lives are not sampled",
    "tangential forces are not carried in: a LAMMPS data file cannot hold pair history, so the input's contacts "
    "start with no tangential force (the same holds for gt-triax only with contact_override)",
    "tangential forces are not read out: under pair_style hybrid/overlay (needed for pair/tracker) compute "
    "pair/local returns no tangential force in LAMMPS 29 Sep 2021, so snapshot and final-state tangential forces, "
    "tangential displacements, sliding flags and the final /contacts/history are written as 0; normal forces are "
    "recomputed from LAMMPS's positions by graintrace's Hertz law (the same formula)",
    "/series: coordination_no_rattlers, elastic_energy, friction_work, rescale_work, energy_balance_error, "
    "unbalanced_force_ratio and sliding_fraction (and damping_work, with contact damping) are NaN (LAMMPS's pair "
    "granular books none of them); "
    "boundary_work and servo_work are sums with the stress at the start of each step (gt-triax: trapezoid)",
    "lateral servo: proportional only, (p - p_target) / (2 K0 relaxation_time) with K0 the Voigt bulk stiffness "
    "of the input (gt-triax: K updated every step, a low-pass filter servo_filter_time and an integral term "
    "servo_integral_time; neither exists here, so dilatancy leaves a steady p offset); a change of the lateral "
    "rate reaches LAMMPS's particles through the periodic images and contacts, ours at once",
    "orientations: LAMMPS atom_style sphere has none; every snapshot 'a' and the final state carry the input's "
    "orientations, each 'b' snapshot the 'a' one turned by dt x (sum of the angular velocities over the pair's "
    "steps, fix ave/atom)",
    "no checkpoints: the loading is one LAMMPS job (checkpoint_minutes and steps are not used)",
    "tangential law: LAMMPS's mindlin_rescale/force takes the slip velocity with the radii r (hertz_mindlin: the "
    "lever r - delta/2 of the torques), does not turn the stored force about the normal with the pair's mean spin "
    "(hertz_mindlin does), and projects it into the new tangent plane (hertz_mindlin: an exact rotation); in the "
    "first step fix deform gives contacts through the periodic boundary no L (image shift): with friction the "
    "trajectories part from gt-triax's (docs/lammps.md gives the measured sizes)",
    "/quasi_static: computed from /series as gt-triax does; the friction-work bound and the unbalanced-force "
    "bound are NaN (not recorded) and so fail; pressure_error_rms/max are over the series rows, not every step",
};

/// Our viscous contact damping (libs/contact/damping.hpp) in pair granular's terms.
/// Ours: c_n = 2 beta_n sqrt(m* k_n), c_t = 2 beta_t sqrt(m* k_t), k_n = 2 E* a and k_t = 8 G* a
/// the tangent stiffnesses. LAMMPS 29 Sep 2021, `damping tsuji e`: eta_n = alpha(e) sqrt(m* knfac)
/// with knfac = 4/3 E* a and alpha(e) Tsuji's polynomial fit (pair_granular.cpp; the LAMMPS
/// documentation of pair granular), and `tangential mindlin_rescale/force NULL x mu`: eta_t =
/// x eta_n. So alpha = 2 beta_n sqrt(k_n / knfac) = 2 sqrt(1.5) beta_n, e solves alpha(e) = alpha
/// (bisection: the fit falls monotonically from 1.27 at e = 0 to 3e-4 at e = 1), and x = c_t / c_n
/// = (beta_t / beta_n) sqrt(k_t / k_n) = (beta_t / beta_n) sqrt(4 G* / E*), with hertz_mindlin's
/// G* and E* (the same as LAMMPS's mixing for one material). `limit_damping` keeps the damped normal force from pulling, as
/// ours. The rules that differ are stated in /lammps/differences.
struct ContactDampingMap {
  double normal_coefficient = 0.0;  ///< hertz/material's damping number: 0 (viscoelastic, off) or e (tsuji)
  double tangential_factor = 0.0;   ///< x of mindlin_rescale/force
  std::string pair_coeff_tail = " damping viscoelastic";
  std::vector<std::string> differences = k_differences;
};

double tsuji_alpha(double e) {  // LAMMPS's fit, as it evaluates it
  return 1.2728 - 4.2783 * e + 11.087 * std::pow(e, 2) - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

ContactDampingMap map_contact_damping(const contact::ContactLaw& law) {
  ContactDampingMap out;
  const double beta_n = law.value("normal_damping_ratio");
  const double beta_t = law.value("tangential_damping_ratio");
  if (beta_n == 0.0 && beta_t == 0.0) return out;
  if (beta_n == 0.0)
    throw bad_input("key 'tangential_damping_ratio': " + format_real(beta_t) +
                    " with normal_damping_ratio 0: pair granular's tangential damping is a multiple of its normal "
                    "damping, so it cannot damp the tangential direction alone; give normal_damping_ratio a value or "
                    "set tangential_damping_ratio to 0");
  const double alpha = 2.0 * std::sqrt(1.5) * beta_n;
  if (!(alpha < tsuji_alpha(0.0)) || !(alpha > tsuji_alpha(1.0)))
    throw bad_input(fmt::format("key 'normal_damping_ratio': {:g} maps to Tsuji's alpha {:.4g}, outside the range "
                                "{:.4g} to {:.4g} that LAMMPS's restitution fit covers (e from 1 to 0)",
                                beta_n, alpha, tsuji_alpha(1.0), tsuji_alpha(0.0)));
  double lo = 0.0, hi = 1.0;  // alpha(lo) > alpha > alpha(hi)
  for (int k = 0; k < 200 && hi - lo > 0.0; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (tsuji_alpha(mid) > alpha ? lo : hi) = mid;
  }
  out.normal_coefficient = std::abs(tsuji_alpha(lo) - alpha) <= std::abs(tsuji_alpha(hi) - alpha) ? lo : hi;
  const double g = law.value("shear_modulus"), nu = law.value("poisson_ratio");
  out.tangential_factor =
      beta_t / beta_n * std::sqrt(4.0 * contact::effective_shear_modulus(g, nu) / contact::effective_young_modulus(g, nu));
  out.pair_coeff_tail = " damping tsuji limit_damping";
  out.differences.push_back(fmt::format(
      "contact damping: normal_damping_ratio {:g} as damping tsuji with restitution {:.17g} (alpha {:.6g} = 2 sqrt(1.5) "
      "x the ratio, for LAMMPS's stiffness 4/3 E* a against our tangent 2 E* a), tangential_damping_ratio {:g} as "
      "mindlin_rescale/force's damping factor {:.6g} (its eta_t is that x eta_n), limit_damping for our never-tensile "
      "normal force; the same coefficients, but LAMMPS damps a sliding contact as well, tangentially inside its "
      "Coulomb cap, where hertz_mindlin damps the tangential direction only while the contact sticks and, with "
      "damping_only_sticking (Kuhn's rule, here {}), neither direction of a sliding contact",
      beta_n, out.normal_coefficient, alpha, beta_t, out.tangential_factor,
      law.value("damping_only_sticking") != 0.0 ? "on" : "off"));
  return out;
}

struct Schedule {
  std::vector<double> axial;  ///< -eps11 after n steps, n = 0 .. steps (our cell's recurrence)
  std::int64_t steps = 0;
};

/// The axial strain of our cell step by step: H11 <- H11 + dt (-rate) H11 (PeriodicCell::advance),
/// until -eps11 reaches final_strain (gt-triax's loop condition).
Schedule axial_schedule(double h0, double rate, double dt, double final_strain, std::int64_t max_steps) {
  Schedule s;
  double h = h0;
  s.axial.push_back(0.0);
  while (s.axial.back() < final_strain) {
    h += dt * (-rate * h);
    s.axial.push_back(-std::log(h / h0));
    if (static_cast<std::int64_t>(s.axial.size()) > max_steps + 1)
      throw bad_input("key 'max_steps': the loading needs more than " + std::to_string(max_steps) + " steps");
  }
  s.steps = static_cast<std::int64_t>(s.axial.size()) - 1;
  return s;
}

/// First step n with -eps11(n) >= strain.
std::int64_t step_at(const Schedule& s, double strain) {
  const auto it = std::lower_bound(s.axial.begin(), s.axial.end(), strain);
  return it == s.axial.end() ? s.steps : static_cast<std::int64_t>(it - s.axial.begin());
}

/// The state of the run at one dumped step, as a System our kernel can evaluate.
struct Converter {
  const dem::System& initial;   ///< the input's system (rows, radii, masses, orientations)
  dem::SimulationOptions options;
  geom::Vec3 centre;            ///< LAMMPS box centre (fixed), m
  geom::Vec3 h0;                ///< our H_0 diagonal, m
  double dt = 0, rate = 0;
  std::unordered_map<std::int64_t, std::size_t> row_of;  ///< graintrace id -> row of initial

  /// Our H_n from LAMMPS's box at step n (its box is one step ahead: B_n = H_n (1 + dt L_{n+1}))
  /// and the lateral rate L_{n+1} the servo chose at step n.
  [[nodiscard]] geom::Vec3 lattice(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                                   double lateral_rate) const {
    const double l[3] = {-rate, lateral_rate, lateral_rate};
    geom::Vec3 h;
    for (int a = 0; a < 3; ++a) h[a] = (hi[static_cast<std::size_t>(a)] - lo[static_cast<std::size_t>(a)]) / (1.0 + dt * l[a]);
    return h;
  }

  /// Fills `out` (a copy of the initial system) from an atoms frame and the touching pairs.
  void fill(dem::System& out, const lammps::DumpFrame& atoms, const fs::path& atoms_file,
            const std::vector<std::pair<std::int64_t, std::int64_t>>& pairs, std::int64_t step,
            const std::map<std::int64_t, geom::Vec3>* rotation) const {
    const std::size_t id = atoms.column("id", atoms_file);
    const std::size_t x = atoms.column("x", atoms_file), vx = atoms.column("vx", atoms_file),
                      wx = atoms.column("omegax", atoms_file), lat = atoms.column("v_lateral_rate_atom", atoms_file);
    if (atoms.rows.size() != initial.particles.size())
      throw io_failure(atoms_file.string() + ": step " + std::to_string(atoms.step) + ": " +
                       std::to_string(atoms.rows.size()) + " atoms, the input has " +
                       std::to_string(initial.particles.size()) + " (LAMMPS lost atoms)");
    const double lateral = atoms.rows.front()[lat];
    const geom::Vec3 h = lattice(atoms.lo, atoms.hi, lateral);
    geom::Mat3 l = geom::Mat3::Zero();
    l(0, 0) = -rate;
    l(1, 1) = lateral;
    l(2, 2) = lateral;
    out = initial;
    out.contacts = dem::ContactStore{};
    out.cell = geom::PeriodicCell(h.asDiagonal().toDenseMatrix());
    out.cell.set_velocity_gradient(l);
    out.step = initial.step + step;
    out.time = initial.time + static_cast<double>(step) * dt;
    const geom::Vec3 lo = centre - 0.5 * h;
    dem::Particles& p = out.particles;
    for (const auto& r : atoms.rows) {
      const auto gid = static_cast<std::int64_t>(std::llround(r[id])) - 1;
      const auto it = row_of.find(gid);
      if (it == row_of.end()) throw io_failure(atoms_file.string() + ": atom id " + std::to_string(gid + 1) + " is not in the input");
      const std::size_t b = it->second;
      const geom::Vec3 xl(r[x], r[x + 1], r[x + 2]);
      const geom::Vec3 u(r[vx], r[vx + 1], r[vx + 2]);
      p.position[b] = out.cell.wrap(xl - lo).position;
      p.velocity[b] = u - l * (xl - centre);
      p.angular_velocity[b] = geom::Vec3(r[wx], r[wx + 1], r[wx + 2]);
      if (rotation != nullptr) {
        const auto t = rotation->find(gid);
        if (t == rotation->end()) throw io_failure("fix ave/atom: no rotation of atom " + std::to_string(gid + 1));
        const double angle = t->second.norm();
        if (angle > 0)
          p.orientation[b] = (geom::Quat(Eigen::AngleAxisd(angle, t->second / angle)) * p.orientation[b]).normalized();
      }
    }
    // LAMMPS's touching pairs, seeded without tangential history; our neighbour build then finds
    // the touching pairs itself and the count is compared.
    std::vector<dem::ContactRecord> records;
    records.reserve(pairs.size());
    const std::size_t width = contact::k_models[contact::find_model(out.law.model)].history_width;
    for (auto [a, b] : pairs) {
      if (a > b) std::swap(a, b);
      const std::size_t ra = row_of.at(a), rb = row_of.at(b);
      const geom::MinimumImage m = out.cell.minimum_image(p.position[ra], p.position[rb]);
      const double distance = m.separation.norm();
      dem::ContactRecord c{};
      c.first_id = a;
      c.second_id = b;
      c.image = m.shift;
      c.branch = m.separation;
      c.normal = m.separation / distance;
      c.overlap = std::max(p.radius[ra] + p.radius[rb] - distance, 0.0);
      c.normal_force = 0;
      c.force = geom::Vec3::Zero();
      c.tangential_force = geom::Vec3::Zero();
      c.tangential_displacement = geom::Vec3::Zero();
      c.sliding = false;
      c.history.assign(width, 0.0);
      records.push_back(std::move(c));
    }
    dem::restore_contacts(out, records);
  }
};

/// Reads the touching pairs (patom1, patom2 of compute property/local) of each frame by step.
std::map<std::int64_t, std::vector<std::pair<std::int64_t, std::int64_t>>> read_pairs(const fs::path& file) {
  std::map<std::int64_t, std::vector<std::pair<std::int64_t, std::int64_t>>> out;
  for (const auto& f : lammps::read_dump(file)) {
    auto& v = out[f.step];
    v.clear();
    for (const auto& r : f.rows)
      v.emplace_back(static_cast<std::int64_t>(std::llround(r[0])) - 1, static_cast<std::int64_t>(std::llround(r[1])) - 1);
  }
  return out;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-lammps";
  // None of a loading stage's optional records (gt-triax's key 'records'): it reads only the state of its input.
  spec.params.reads({});
  spec.summary = "gt-triax's triaxial loading run by LAMMPS over MPI, converted into a graintrace.triax file";
  spec.min_inputs = 1;
  spec.max_inputs = 1;
  stages::declare_engine_params(spec.params);
  stages::declare_triaxial_loading_params(spec.params);
  spec.params
      .integer("ranks", 1, "", "MPI ranks of the LAMMPS job (mpirun -np ranks lmp)", Range::closed(1, 65536))
      .string("lammps", "lmp", "LAMMPS program: a path, or a name looked up on PATH (Debian package lammps: lmp)")
      .string("mpirun", "mpirun", "MPI launcher: a path, or a name looked up on PATH (Debian package openmpi-bin)")
      .boolean("keep_lammps_files", false, "keep OUTPUT.lammps/ (input, data, log, dumps) after a successful run");
  return run_app(argc, argv, spec, [](AppContext& context) {
    const auto start = std::chrono::steady_clock::now();
    const Params& params = context.params;
    const std::string input = context.inputs.front().string();

    // Programs first: a machine without LAMMPS is told so before any work.
    const auto lmp = lammps::find_program(params.string("lammps"));
    if (!lmp)
      throw bad_input("key 'lammps': program '" + params.string("lammps") +
                      "' not found (not on PATH, or not executable); install LAMMPS (Debian: apt-get install lammps)");
    const auto mpirun = lammps::find_program(params.string("mpirun"));
    if (!mpirun)
      throw bad_input("key 'mpirun': program '" + params.string("mpirun") +
                      "' not found (not on PATH, or not executable); install an MPI launcher (Debian: apt-get install "
                      "openmpi-bin)");

    stages::Scene scene = stages::read_scene(input);
    if (scene.kind == "graintrace.packing")
      throw bad_input(input + ": attribute /schema is graintrace.packing; gt-lammps loads a compacted state (run "
                      "gt-compact first)");
    dem::System& system = scene.system;
    stages::apply_contact_law(params, scene.law, input, system);
    if (system.law.model != "hertz_mindlin")
      throw bad_input("key 'model': '" + system.law.model + "' has no LAMMPS counterpart" +
                      (system.law.model == "jager"
                           ? std::string(" (LAMMPS has no Jaeger / full Cattaneo-Mindlin tangential model; run jager "
                                         "with gt-triax)")
                           : std::string()) +
                      "; gt-lammps runs hertz_mindlin (pair granular hertz/material + tangential mindlin_rescale/force)");
    if (system.law.value("body_damping_ratio") != 0.0)
      throw bad_input("key 'body_damping_ratio': " + format_real(system.law.value("body_damping_ratio")) +
                      ": LAMMPS has no damping of a body's velocity fluctuation about the affine field (fix viscous "
                      "damps the total velocity, so it would resist the deformation itself); set it to 0");
    const ContactDampingMap damping = map_contact_damping(system.law);
    if (params.real("local_damping") != 0.0)
      throw bad_input("key 'local_damping': LAMMPS has no Cundall local damping; set it to 0");
    const geom::Mat3 h = system.cell.lattice();
    if (h(0, 1) != 0 || h(0, 2) != 0 || h(1, 0) != 0 || h(1, 2) != 0 || h(2, 0) != 0 || h(2, 1) != 0)
      throw bad_input(input + ": dataset /particles/all/box/edges: the cell is not orthogonal; gt-lammps writes "
                      "orthogonal LAMMPS boxes only");

    // The input's contacts without tangential history: what LAMMPS starts from.
    std::vector<dem::ContactRecord> seeded = scene.contacts;
    double dropped = 0;
    for (auto& r : seeded) {
      dropped = std::max(dropped, r.tangential_force.norm());
      std::fill(r.history.begin(), r.history.end(), 0.0);
    }
    stages::seed_contacts(system, seeded, scene.law);
    if (dropped > 0)
      spdlog::warn("{}: the input's tangential forces (largest {:.3g} N) are not carried into LAMMPS: its contacts "
                   "start with no tangential history",
                   input, dropped);
    const dem::SimulationOptions options = stages::simulation_options(params, context.threads, context.adapt_threads);
    dem::Simulation simulation(system, options);
    simulation.refresh();
    const double dt = simulation.time_step();
    const double skin = simulation.skin();
    const double target = params.real("target_pressure");
    const double d50 = dem::mass_median_diameter(system.particles);
    double rate = params.real("axial_strain_rate");
    std::string rate_source = "key 'axial_strain_rate' = " + format_real(rate);
    if (rate == 0) {
      rate = params.real("inertial_number") / dem::inertial_number(1.0, target, d50, system.density) / 1.5;
      rate_source = fmt::format("key 'inertial_number' = {} (at target_pressure {:.4g} Pa, D50 {:.4g} m)",
                                format_real(params.real("inertial_number")), target, d50);
    }
    if (!(rate > 0)) throw bad_input(rate_source + " gives no axial rate (" + format_real(rate) + " s-1)");
    stages::check_strain_per_step(rate, dt, rate_source);
    stages::check_material_for_pressure(system, target, params.real("max_overlap_ratio"), "target_pressure");
    const Schedule schedule = axial_schedule(h(0, 0), rate, dt, params.real("final_strain"), params.integer("max_steps"));
    const std::int64_t steps = schedule.steps;

    // The lateral servo (proportional, fixed modulus 2 K0) and the rate of the first step.
    const double modulus = 2.0 * simulation.bulk_stiffness();
    const double tau = params.real("relaxation_time");
    const double bound = params.real("max_lateral_rate");
    if (!(modulus > 0)) throw bad_input(input + ": the input has no touching contacts (bulk stiffness 0): no servo modulus");
    auto lateral_rate = [&](double p) { return 0.5 * rate + std::clamp((p - target) / (modulus * tau), -bound, bound); };
    const geom::Mat3 stress0 = simulation.stress();
    const double first_lateral = lateral_rate(stress0.trace() / 3.0);
    const geom::Vec3 l1(-rate, first_lateral, first_lateral);
    const geom::Vec3 h0(h(0, 0), h(1, 1), h(2, 2));
    const geom::Vec3 centre = 0.5 * h0;
    geom::Vec3 b0;
    for (int a = 0; a < 3; ++a) b0[a] = h0[a] + dt * (l1[a] * h0[a]);  // our H_1 (PeriodicCell::advance)

    // The initial snapshots, journal start and the forces of step 0 under H_0 and under H_1.
    stages::Snapshots snapshots;
    const double increment = params.real("snapshot_increment");
    std::vector<double> snapshot_strains = params.real_list("snapshot_strains");
    std::sort(snapshot_strains.begin(), snapshot_strains.end());
    struct Due {
      std::int64_t step;
      std::string name;
      std::int64_t window;  ///< b snapshots: steps since their a snapshot (0 for a)
    };
    std::vector<Due> due;
    for (std::size_t k = 0; k < snapshot_strains.size(); ++k)
      if (snapshot_strains[k] + increment <= params.real("final_strain")) {
        const std::int64_t na = step_at(schedule, snapshot_strains[k]);
        const std::int64_t nb = step_at(schedule, snapshot_strains[k] + increment);
        due.push_back({na, std::to_string(k) + "a", 0});
        due.push_back({nb, std::to_string(k) + "b", nb - na});
      }
    const dem::System initial = system;  // step 0, with its own L (as gt-triax's first record)
    const std::vector<dem::ContactRecord> initial_contacts = dem::contact_records(system);
    std::vector<geom::Vec3> force_h0(system.particles.size());
    for (std::size_t b = 0; b < force_h0.size(); ++b) force_h0[b] = system.particles.force[b];
    std::vector<geom::Vec3> force_h1(system.particles.size());
    {
      dem::System shifted = system;
      shifted.cell.set_lattice(b0.asDiagonal().toDenseMatrix());
      dem::Simulation s(shifted, options);
      s.refresh();
      for (std::size_t b = 0; b < force_h1.size(); ++b) force_h1[b] = shifted.particles.force[b];
    }

    // The LAMMPS job's folder.
    const fs::path work = fs::path(context.output.string() + ".lammps");
    std::error_code ec;
    fs::remove_all(work, ec);
    fs::create_directories(work, ec);
    if (ec) throw io_failure(work.string() + ": cannot create the LAMMPS folder: " + ec.message());

    // A position as the image inside LAMMPS's first box [c - H_1/2, c + H_1/2): an image of ours
    // under the period H_1 of our first step, so its affine velocity follows from where it lies.
    auto in_first_box = [&](const geom::Vec3& x) {
      geom::Vec3 w;
      for (int a = 0; a < 3; ++a) {
        const double lo = centre[a] - 0.5 * b0[a];
        const double s = (x[a] - lo) / b0[a];
        w[a] = lo + b0[a] * (s - std::floor(s));
        if (w[a] >= lo + b0[a]) w[a] = lo;
      }
      return w;
    };
    // Data file: positions as ours (LAMMPS wraps them with the period of its box, our H_1);
    // velocities u = v' + L_1 (x - c) with the first step's extra half kick taken out.
    {
      std::ofstream data(work / "data.gt-lammps");
      const dem::Particles& p = system.particles;
      data << "graintrace state " << input << " for gt-lammps, SI units (atom_style sphere)\n\n";
      data << p.size() << " atoms\n1 atom types\n\n";
      for (int a = 0; a < 3; ++a)
        data << num(centre[a] - 0.5 * b0[a]) << ' ' << num(centre[a] + 0.5 * b0[a]) << ' ' << "xyz"[a] << "lo "
             << "xyz"[a] << "hi\n";
      data << "\nAtoms # sphere\n\n";
      for (std::size_t b = 0; b < p.size(); ++b) {
        const geom::Vec3 x = in_first_box(p.position[b]);
        const double density = p.mass[b] / (4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[b], 3));
        data << p.id[b] + 1 << " 1 " << num(2.0 * p.radius[b]) << ' ' << num(density) << ' ' << num(x[0]) << ' '
             << num(x[1]) << ' ' << num(x[2]) << '\n';
      }
      data << "\nVelocities\n\n";
      for (std::size_t b = 0; b < p.size(); ++b) {
        const geom::Vec3 x = in_first_box(p.position[b]);
        data << p.id[b] + 1;
        for (int a = 0; a < 3; ++a) {
          const double u = p.velocity[b][a] + l1[a] * (x[a] - centre[a]) +
                           0.5 * dt / p.mass[b] * (force_h0[b][a] - force_h1[b][a]);
          data << ' ' << num(u / (1.0 + 0.5 * dt * l1[a]));
        }
        for (int a = 0; a < 3; ++a) data << ' ' << num(p.angular_velocity[b][a]);
        data << '\n';
      }
      if (!data) throw io_failure((work / "data.gt-lammps").string() + ": write failed");
    }

    // The input script.
    const double shear = system.law.value("shear_modulus");
    const double poisson = system.law.value("poisson_ratio");
    const double young = 2.0 * shear * (1.0 + poisson);
    const double friction = system.law.value("friction");
    const std::int64_t series_interval = params.integer("series_interval");
    std::set<std::int64_t> dump_steps;
    for (const auto& d : due)
      if (d.step > 0) dump_steps.insert(d.step);
    dump_steps.insert(steps);
    std::string next = "0";
    {
      std::int64_t previous = -1;
      std::vector<std::string> terms;
      for (const std::int64_t s : dump_steps) {
        terms.push_back(previous < 0 ? fmt::format("(step<{0})*{0}", s)
                                     : fmt::format("(step>={0})*(step<{1})*{1}", previous, s));
        previous = s;
      }
      terms.push_back(fmt::format("(step>={})*{}", previous, steps + 1000000));
      next = fmt::format("{}", fmt::join(terms, "+"));
    }
    const double flush_scale = 1.0 + 0.25 * skin / (2.0 * *std::max_element(system.particles.radius.begin(),
                                                                             system.particles.radius.end()));
    {
      std::ofstream in(work / "in.gt-lammps");
      in << "# written by gt-lammps from " << input << " (see gt-lammps --help and docs/lammps.md)\n"
         << "units si\natom_style sphere\ndimension 3\nboundary p p p\ncomm_modify vel yes\natom_modify map array\n"
         << "read_data data.gt-lammps\n"
         << "pair_style hybrid/overlay granular tracker finite\n"
         << "pair_coeff * * granular hertz/material " << num(young) << ' ' << num(damping.normal_coefficient) << ' '
         << num(poisson)
         << " tangential mindlin_rescale/force NULL " << num(damping.tangential_factor) << ' ' << num(friction)
         << damping.pair_coeff_tail << "\n"
         << "pair_coeff * * tracker\n"
         << "neighbor " << num(skin) << " bin\nneigh_modify delay 0 every 1 check yes\n"
         << "timestep " << num(dt) << "\n"
         << "fix integrate all nve/sphere\n"
         << "compute peculiar all temp/deform\n"
         << "compute stress all pressure peculiar\n"
         << "compute erot all erotate/sphere\n"
         << "compute contacts all contact/atom\n"
         << "compute z all reduce sum c_contacts\n"
         << "compute pairs all property/local patom1 patom2 cutoff radius\n"
         << "# the stress of this step with this step's box, before fix deform changes it\n"
         << "fix stress all ave/time 1 1 1 c_stress[1] c_stress[2] c_stress[3] c_stress[4] c_stress[5] c_stress[6]\n"
         << "variable p equal (f_stress[1]+f_stress[2]+f_stress[3])/3\n"
         << "variable axial_rate equal " << num(-rate) << "\n"
         << "# the feedback, clamped to +-max_lateral_rate (LAMMPS has no scalar min/max: 0/1 factors)\n"
         << "variable feedback equal (v_p-" << num(target) << ")/" << num(modulus * tau) << "\n"
         << "variable lateral_rate equal " << num(0.5 * rate) << "+v_feedback*(abs(v_feedback)<=" << num(bound)
         << ")+" << num(bound) << "*(v_feedback>" << num(bound) << ")-" << num(bound) << "*(v_feedback<" << num(-bound)
         << ")\n"
         << "variable lateral_rate_atom atom v_lateral_rate\n"
         << "variable power equal -vol*(v_axial_rate*f_stress[1]+v_lateral_rate*(f_stress[2]+f_stress[3]))\n"
         << "variable servo_power equal -(v_p-" << num(target) << ")*vol*(v_axial_rate+2*v_lateral_rate)\n"
         << "fix work all ave/time 1 1 1 v_power v_servo_power ave running\n"
         << "variable lx0 equal " << num(b0[0]) << "\nvariable ly0 equal " << num(b0[1]) << "\nvariable lz0 equal "
         << num(b0[2]) << "\n"
         << "variable dx equal lx-v_lx0+dt*lx*v_axial_rate\nvariable rx equal (lx+dt*lx*v_axial_rate)*v_axial_rate\n"
         << "variable dy equal ly-v_ly0+dt*ly*v_lateral_rate\nvariable ry equal (ly+dt*ly*v_lateral_rate)*v_lateral_rate\n"
         << "variable dz equal lz-v_lz0+dt*lz*v_lateral_rate\nvariable rz equal (lz+dt*lz*v_lateral_rate)*v_lateral_rate\n"
         << "fix deform all deform 1 x variable v_dx v_rx y variable v_dy v_ry z variable v_dz v_rz remap v\n"
         << "# m L u: the difference between LAMMPS's total-velocity and our fluctuation equations of motion\n"
         << "variable fx atom mass*v_axial_rate*vx\nvariable fy atom mass*v_lateral_rate*vy\n"
         << "variable fz atom mass*v_lateral_rate*vz\n"
         << "fix affine all addforce v_fx v_fy v_fz\n"
         << "fix tracker all pair/tracker 1 id1 id2 time/created time/broken\n"
         << "dump tracker all local 1 tracker.dump f_tracker[1] f_tracker[2] f_tracker[3] f_tracker[4]\n"
         << "dump_modify tracker format float %.17g\n"
         << "variable next equal " << next << "\n"
         << "dump atoms all custom 1 atoms.dump id x y z vx vy vz omegax omegay omegaz v_lateral_rate_atom\n"
         << "dump_modify atoms every v_next sort id format float %.17g\n"
         << "dump pairs all local 1 pairs.dump c_pairs[1] c_pairs[2]\n"
         << "dump_modify pairs every v_next\n";
      in << "compute omega all property/atom omegax omegay omegaz\n";
      for (std::size_t k = 0; k < due.size(); ++k) {
        if (due[k].window <= 0) continue;
        in << "fix rot" << k << " all ave/atom 1 " << due[k].window << ' ' << due[k].step << " c_omega[1] c_omega[2] c_omega[3]\n"
           << "dump rot" << k << " all custom " << due[k].step << " rot" << k << ".dump id f_rot" << k << "[1] f_rot"
           << k << "[2] f_rot" << k << "[3]\n"
           << "dump_modify rot" << k << " format float %.17g\n";
      }
      in << "thermo_style custom step time lx ly lz vol f_stress[1] f_stress[2] f_stress[3] f_stress[4] f_stress[5] "
            "f_stress[6] c_z c_peculiar[1] c_peculiar[2] c_peculiar[3] c_erot v_lateral_rate v_power f_work[1] "
            "v_servo_power f_work[2]\n"
         << "thermo_modify norm no lost error format float %.17g\n"
         << "thermo " << series_interval << "\n"
         << "run " << steps << "\n"
         << "# flush fix pair/tracker: separate every pair a little (within the skin) so that every contact still\n"
         << "# touching is recorded as broken at the next step, with its creation time\n"
         << "undump atoms\nundump pairs\n";
      for (std::size_t k = 0; k < due.size(); ++k)
        if (due[k].window > 0) in << "undump rot" << k << "\nunfix rot" << k << "\n";
      in << "unfix deform\nunfix affine\nunfix work\nunfix stress\nthermo_style custom step\n"
         << "change_box all x scale " << num(flush_scale) << " y scale " << num(flush_scale) << " z scale "
         << num(flush_scale) << " remap\n"
         << "velocity all set 0 0 0\n"
         << "run 1\n";
      if (!in) throw io_failure((work / "in.gt-lammps").string() + ": write failed");
    }

    // The MPI job.
    const auto ranks = params.integer("ranks");
    std::vector<std::string> command = {mpirun->string(), "-np", std::to_string(ranks)};
    if (::geteuid() == 0) command.push_back("--allow-run-as-root");
    command.insert(command.end(), {"--oversubscribe", "--bind-to", "none", lmp->string(), "-in", "in.gt-lammps", "-log",
                                   "log.lammps", "-echo", "none", "-screen", "none", "-nocite"});
    spdlog::info("{} particles, D50 {:.4g} m, axial rate {:.4g} s-1, dt {:.4g} s: {} steps to -eps11 = {}; running {}",
                 system.particles.size(), d50, rate, dt, steps, params.real("final_strain"),
                 fmt::format("{}", fmt::join(command, " ")));
    const auto lammps_start = std::chrono::steady_clock::now();
    const int status = lammps::run_program(command, work, work / "mpirun.out");
    const double lammps_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - lammps_start).count();
    if (status != 0) {
      const std::string error = lammps::first_error_line({work / "log.lammps", work / "mpirun.out"});
      std::string tail;
      if (error.empty()) {
        std::ifstream out(work / "mpirun.out");
        std::string line;
        while (std::getline(out, line))
          if (!line.empty()) tail = line;
      }
      throw io_failure("LAMMPS failed (" + mpirun->string() + " exit " + std::to_string(status) +
                       "): " + (error.empty() ? "no ERROR line; last output: " + tail : error) + " (see " +
                       (work / "log.lammps").string() + ")");
    }

    // Series from the thermo rows.
    const fs::path log_file = work / "log.lammps";
    const lammps::Thermo thermo = lammps::read_thermo(log_file);
    Converter convert{initial, options, centre, h0, dt, rate, {}};
    for (std::size_t b = 0; b < initial.particles.size(); ++b) convert.row_of[initial.particles.id[b]] = b;
    double solid_volume = 0;
    for (const double r : initial.particles.radius) solid_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const auto c_step = thermo.column("Step", log_file), c_lx = thermo.column("Lx", log_file),
               c_s = thermo.column("f_stress[1]", log_file), c_z = thermo.column("c_z", log_file),
               c_k = thermo.column("c_peculiar[1]", log_file), c_rot = thermo.column("c_erot", log_file),
               c_lat = thermo.column("v_lateral_rate", log_file), c_power = thermo.column("v_power", log_file),
               c_work = thermo.column("f_work[1]", log_file), c_servo = thermo.column("v_servo_power", log_file),
               c_servo_work = thermo.column("f_work[2]", log_file);
    struct Row {
      std::int64_t step;
      double time;
      geom::Vec3 strain;
      std::array<double, 6> stress;
      double p, q, e, z;
      std::int64_t contacts;
      double kinetic, rotational, boundary_work, servo_work, inertial;
    };
    std::vector<Row> rows;
    double error_square = 0, error_max = 0;
    for (const auto& r : thermo.rows) {
      Row row{};
      row.step = static_cast<std::int64_t>(std::llround(r[c_step]));
      if (row.step > steps) continue;
      row.time = initial.time + static_cast<double>(row.step) * dt;
      const std::array<double, 3> lo{0, 0, 0}, hi{r[c_lx], r[c_lx + 1], r[c_lx + 2]};
      const geom::Vec3 hn = convert.lattice(lo, hi, r[c_lat]);
      row.strain = geom::Vec3(-schedule.axial[static_cast<std::size_t>(row.step)], std::log(hn[1] / h0[1]),
                              std::log(hn[2] / h0[2]));
      for (int k = 0; k < 6; ++k) row.stress[static_cast<std::size_t>(k)] = r[c_s + static_cast<std::size_t>(k)];
      row.p = (row.stress[0] + row.stress[1] + row.stress[2]) / 3.0;
      row.q = row.stress[0] - 0.5 * (row.stress[1] + row.stress[2]);
      row.e = hn[0] * hn[1] * hn[2] / solid_volume - 1.0;
      row.z = r[c_z] / static_cast<double>(initial.particles.size());
      row.contacts = std::llround(r[c_z] / 2.0);
      row.kinetic = 0.5 * (r[c_k] + r[c_k + 1] + r[c_k + 2]);
      row.rotational = r[c_rot];
      // Running means over steps 0..n of the power of each next step: the work of steps 1..n.
      const double samples = static_cast<double>(row.step + 1);
      row.boundary_work = dt * (samples * r[c_work] - r[c_power]);
      row.servo_work = dt * (samples * r[c_servo_work] - r[c_servo]);
      row.inertial = dem::inertial_number(std::abs(-rate - r[c_lat]), row.p, d50, initial.density);
      const double error = (row.p - target) / target;
      error_square += error * error;
      error_max = std::max(error_max, std::abs(error));
      rows.push_back(row);
    }
    // Step 0 is the input state: LAMMPS's setup evaluates it in its box one step ahead (our H_1),
    // so the row is our own evaluation of the same positions in H_0.
    if (!rows.empty() && rows.front().step == 0) {
      Row& r0 = rows.front();
      const int index[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
      for (int k = 0; k < 6; ++k) r0.stress[static_cast<std::size_t>(k)] = stress0(index[k][0], index[k][1]);
      r0.p = stress0.trace() / 3.0;
      r0.q = stress0(0, 0) - 0.5 * (stress0(1, 1) + stress0(2, 2));
      r0.contacts = static_cast<std::int64_t>(initial_contacts.size());
      r0.z = 2.0 * static_cast<double>(initial_contacts.size()) / static_cast<double>(initial.particles.size());
      r0.strain = geom::Vec3::Zero();
      r0.e = initial.cell.volume() / solid_volume - 1.0;
      r0.inertial = dem::inertial_number(std::abs(-rate - first_lateral), r0.p, d50, initial.density);
    }
    if (rows.empty() || rows.back().step != steps)
      throw io_failure(log_file.string() + ": the thermo output does not reach step " + std::to_string(steps));

    // Snapshots and the final state from the dumps.
    const auto atoms_frames = lammps::read_dump(work / "atoms.dump");
    const auto pairs = read_pairs(work / "pairs.dump");
    std::map<std::int64_t, const lammps::DumpFrame*> atoms_at;
    for (const auto& f : atoms_frames) atoms_at[f.step] = &f;
    auto state_at = [&](std::int64_t step, const std::map<std::int64_t, geom::Vec3>* rotation, dem::System& out) {
      const auto a = atoms_at.find(step);
      const auto c = pairs.find(step);
      if (a == atoms_at.end() || c == pairs.end())
        throw io_failure((work / "atoms.dump").string() + ": no frame at step " + std::to_string(step));
      convert.fill(out, *a->second, work / "atoms.dump", c->second, step, rotation);
      dem::Simulation s(out, options);
      s.refresh();
      const auto touching = dem::contact_records(out).size();
      if (touching != c->second.size())
        spdlog::warn("step {}: LAMMPS lists {} touching pairs, our neighbour search finds {}", step, c->second.size(),
                     touching);
    };
    for (std::size_t k = 0; k < due.size(); ++k) {
      const double strain = -schedule.axial[static_cast<std::size_t>(due[k].step)];
      if (due[k].step == 0 && due[k].window == 0) {
        snapshots.take(due[k].name, initial, strain);
        continue;
      }
      std::map<std::int64_t, geom::Vec3> rotation;
      if (due[k].window > 0) {
        const fs::path file = work / ("rot" + std::to_string(k) + ".dump");
        for (const auto& f : lammps::read_dump(file)) {
          if (f.step != due[k].step) continue;
          for (const auto& r : f.rows)
            rotation[static_cast<std::int64_t>(std::llround(r[0])) - 1] =
                geom::Vec3(r[1], r[2], r[3]) * (dt * static_cast<double>(due[k].window));
        }
        if (rotation.size() != initial.particles.size())
          throw io_failure(file.string() + ": no complete frame at step " + std::to_string(due[k].step));
      }
      dem::System snapshot;
      state_at(due[k].step, due[k].window > 0 ? &rotation : nullptr, snapshot);
      snapshots.take(due[k].name, snapshot, strain);
    }
    dem::System final_state;
    state_at(steps, nullptr, final_state);
    final_state.cell.set_velocity_gradient(geom::Mat3::Zero());

    // The journal from fix pair/tracker.
    std::set<std::pair<std::int64_t, std::int64_t>> initial_pairs;
    for (const auto& c : initial_contacts) initial_pairs.insert({c.first_id, c.second_id});
    struct Event {
      std::int64_t step;
      std::uint8_t kind;
      std::int64_t a, b;
    };
    std::vector<Event> events;
    std::size_t censored = 0;
    // Frames after the main run's last one are the flush: those contacts were still touching.
    bool last_seen = false;
    for (const auto& f : lammps::read_dump(work / "tracker.dump")) {
      const bool flush = f.step > steps || (f.step == steps && last_seen);
      if (f.step == steps) last_seen = true;
      for (const auto& r : f.rows) {
        std::int64_t a = std::llround(r[0]) - 1, b = std::llround(r[1]) - 1;
        if (a > b) std::swap(a, b);
        const std::int64_t created = std::llround(r[2] / dt), broken = std::llround(r[3] / dt);
        if (created > 0 || initial_pairs.count({a, b}) == 0) events.push_back({created, 0, a, b});
        if (!flush) events.push_back({broken, 1, a, b});
        else ++censored;
      }
    }
    std::stable_sort(events.begin(), events.end(), [](const Event& x, const Event& y) { return x.step < y.step; });
    // Through the journal gt-triax keeps (counts per particle, /journal/initial with its strong
    // flags); no strong/weak crossings (interval 0): pair/tracker records none.
    stages::Journal journal(initial, initial.cell.lattice(), params.real("strong_force_ratio"), 0);
    for (const auto& ev : events) {
      const dem::ContactEvent e{ev.kind == 0 ? dem::ContactEventKind::created : dem::ContactEventKind::broken,
                                ev.step + initial.step, 0.0, ev.a, ev.b, 0.0, geom::Vec3::Zero()};
      journal.record({&e, 1}, -schedule.axial[static_cast<std::size_t>(std::min(ev.step, steps))], 0.0);
    }
    const std::size_t final_contacts = dem::contact_records(final_state).size();
    if (censored != final_contacts)
      spdlog::warn("fix pair/tracker: {} contacts still touching at the end, the final state has {}", censored,
                   final_contacts);

    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    io::AtomicOutput output(context.output);
    {
      io::File file = io::File::create(output.temp_path());
      const io::Group root = file.root();
      io::stamp(root, io::schema("graintrace.triax"), context.provenance.program, context.provenance.version);
      stages::write_state(root, final_state, initial.cell.lattice(), "triax");
      // What LAMMPS can give of gt-triax's records: no strong/weak crossings, no tracks.
      root.set_attribute("records", std::string("journal snapshots"));
      // The series through the writer gt-triax uses, with NaN where LAMMPS books nothing.
      stages::Series series(series_interval, false);
      for (const auto& r : rows) {
        dem::Diagnostics d;
        d.step = r.step + initial.step;
        d.time = r.time;
        const int index[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
        for (int k = 0; k < 6; ++k) {
          d.stress(index[k][0], index[k][1]) = r.stress[static_cast<std::size_t>(k)];
          d.stress(index[k][1], index[k][0]) = r.stress[static_cast<std::size_t>(k)];
        }
        d.pressure = r.p;
        d.deviator_stress = r.q;
        d.void_ratio = r.e;
        d.coordination = r.z;
        d.coordination_no_rattlers = k_nan;
        d.contact_count = r.contacts;
        d.translational_kinetic_energy = r.kinetic;
        d.rotational_kinetic_energy = r.rotational;
        d.normal_elastic_energy = k_nan;
        d.tangential_elastic_energy = 0.0;
        d.boundary_work = r.boundary_work;
        d.friction_work = k_nan;
        d.damping_work = damping.normal_coefficient > 0.0 ? k_nan : 0.0;  // LAMMPS books no damping work
        d.rescale_work = k_nan;
        d.energy_balance_error = k_nan;
        d.unbalanced_force_ratio = k_nan;
        d.inertial_number = r.inertial;
        d.sliding_fraction = k_nan;
        series.add(d, r.strain, r.servo_work);
      }
      series.write(root);
      journal.write(root);
      snapshots.write(root);
      (void)report::write_quasi_static(root, params, std::sqrt(error_square / static_cast<double>(rows.size())), error_max,
                         rows.back().servo_work);
      {
        const io::Group g = root.create_group("lammps");
        std::string version;
        {
          std::ifstream in(log_file);
          std::getline(in, version);
        }
        g.set_attribute("lammps_version", version);
        g.set_attribute("ranks", static_cast<std::int64_t>(ranks));
        g.set_attribute("command", fmt::format("{}", fmt::join(command, " ")));
        g.set_attribute("input_script", read_text(work / "in.gt-lammps"));
        g.set_attribute("wall_seconds", lammps_seconds);
        g.write_strings("differences", damping.differences, "");
      }
      io::write_provenance(root, context.provenance, wall);
      file.close();
    }
    output.commit();
    if (!params.boolean("keep_lammps_files")) fs::remove_all(work, ec);
    const Row& last = rows.back();
    spdlog::info("reached -eps11 {:.4f}: p {:.5g} Pa, q/p {:.4f}, void ratio {:.4f}; {} journal events, {} snapshots",
                 -last.strain[0], last.p, last.q / last.p, last.e, events.size(), snapshots.size());
    spdlog::info("LAMMPS ({} rank(s)): {:.3f} s for {} steps of {} particles: {:.4g} particle-steps/s", ranks,
                 lammps_seconds, steps, initial.particles.size(),
                 static_cast<double>(steps) * static_cast<double>(initial.particles.size()) / lammps_seconds);
    for (const auto& d : damping.differences) spdlog::info("LAMMPS-made file: {}", d);
  });
}
