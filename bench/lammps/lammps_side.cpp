// The graintrace half of the LAMMPS side-by-side comparison (bench/lammps/run.sh).
//   graintrace_lammps_side export DATA PARAMS   write the jammed packing as a LAMMPS data file
//                                               (atom_style sphere, SI) and the run's
//                                               parameters as LAMMPS variables (dt, skin, E, nu, mu)
//   graintrace_lammps_side run STEPS THREADS    step the same packing with the same model, time
//                                               step and skin; print particle-steps/s and the
//                                               kernel's time split
//   graintrace_lammps_side export-state STATE DATA PARAMS
//                                               the same export for a graintrace.state file (the
//                                               triaxial mode of run.sh): its spheres, and dt and
//                                               skin as gt-triax's defaults set them on it
// The static halves start from the cached packing of bench/common/jammed_packing.hpp at rest with
// no tangential history, static cell (L = 0), no damping of any kind.
#include "../common/jammed_packing.hpp"

#include <graintrace/stages/state_io.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace graintrace::dem;

namespace {

SimulationOptions comparison_options(int threads) {
  SimulationOptions o;
  o.threads = threads;
  o.local_damping = 0.0;  // LAMMPS's nve/sphere has no Cundall damping
  return o;
}

int export_lammps(System& s, const std::string& data_path, const std::string& params_path) {
  Simulation sim(s, comparison_options(1));
  const Mat3& h = s.cell.lattice();
  if (h(0, 1) != 0.0 || h(0, 2) != 0.0 || h(1, 0) != 0.0 || h(1, 2) != 0.0 || h(2, 0) != 0.0 || h(2, 1) != 0.0) {
    std::fprintf(stderr, "export: the cell is not orthogonal; this exporter writes orthogonal boxes only\n");
    return 2;
  }
  std::FILE* data = std::fopen(data_path.c_str(), "w");
  if (data == nullptr) return 4;
  const Particles& p = s.particles;
  std::fprintf(data, "graintrace jammed packing, %zu spheres, SI units (atom_style sphere)\n\n", p.size());
  std::fprintf(data, "%zu atoms\n1 atom types\n\n", p.size());
  std::fprintf(data, "0 %.17g xlo xhi\n0 %.17g ylo yhi\n0 %.17g zlo zhi\n\nAtoms # sphere\n\n", h(0, 0), h(1, 1),
               h(2, 2));
  const double density = s.density;
  for (std::size_t b = 0; b < p.size(); ++b) {
    const Vec3 x = s.cell.wrap(p.position[b]).position;
    std::fprintf(data, "%lld 1 %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(p.id[b] + 1),
                 2.0 * p.radius[b], density, x[0], x[1], x[2]);
  }
  std::fclose(data);
  std::FILE* params = std::fopen(params_path.c_str(), "w");
  if (params == nullptr) return 4;
  const double shear_modulus = s.law.value("shear_modulus");
  const double poisson_ratio = s.law.value("poisson_ratio");
  const double young_modulus = 2.0 * shear_modulus * (1.0 + poisson_ratio);
  const double friction = s.law.value("friction");
  std::fprintf(params, "# written by graintrace_lammps_side export\n");
  std::fprintf(params, "variable dt equal %.17g\n", sim.time_step());
  std::fprintf(params, "variable skin equal %.17g\n", sim.skin());
  std::fprintf(params, "variable E equal %.17g\n", young_modulus);
  std::fprintf(params, "variable nu equal %.17g\n", poisson_ratio);
  std::fprintf(params, "variable mu equal %.17g\n", friction);
  // For the triaxial mode's lateral barostat: the state's mean stress and its affine bulk stiffness.
  sim.refresh();
  std::fprintf(params, "variable p0 equal %.17g\n", sim.stress().trace() / 3.0);
  std::fprintf(params, "variable bulk equal %.17g\n", sim.bulk_stiffness());
  std::fclose(params);
  std::printf("exported %zu spheres: dt %.6g s, skin %.6g m, E %.6g Pa, nu %.3g, mu %.3g\n", p.size(), sim.time_step(),
              sim.skin(), young_modulus, poisson_ratio, friction);
  return 0;
}

int run(std::int64_t steps, int threads) {
  System s = graintrace::bench::jammed_packing(GRAINTRACE_BENCH_CACHE);
  Simulation sim(s, comparison_options(threads));
  sim.rebuild();  // setup, as LAMMPS's (untimed) setup before its loop
  const KernelTiming before = sim.timing();
  const std::int64_t rebuilds = sim.rebuild_count();
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const KernelTiming& t = sim.timing();
  const Diagnostics d = compute_diagnostics(s);
  const double rate = static_cast<double>(steps) * static_cast<double>(s.particles.size()) / seconds;
  std::printf("graintrace threads %d: %lld steps, loop %.4f s, %.4g particle-steps/s, p %.6g Pa, Z %.4f, "
              "pairs %zu, rebuilds %lld\n",
              sim.threads(), static_cast<long long>(steps), seconds, rate, d.pressure, d.coordination,
              s.contacts.size(), static_cast<long long>(sim.rebuild_count() - rebuilds));
  std::printf("graintrace threads %d split: force %.4f s, gather+kick %.4f s, integrate %.4f s, neighbour %.4f s\n",
              sim.threads(), t.force - before.force, t.gather - before.gather, t.integrate - before.integrate,
              t.neighbour - before.neighbour);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "export" && argc == 4) {
    System s = graintrace::bench::jammed_packing(GRAINTRACE_BENCH_CACHE);
    return export_lammps(s, argv[2], argv[3]);
  }
  if (mode == "export-state" && argc == 5) {
    graintrace::stages::Scene scene = graintrace::stages::read_scene(argv[2]);
    if (!scene.law || scene.kind != "graintrace.state") {
      std::fprintf(stderr, "export-state: %s is not a graintrace.state file\n", argv[2]);
      return 2;
    }
    scene.system.law = *scene.law;
    return export_lammps(scene.system, argv[3], argv[4]);
  }
  if (mode == "run" && argc == 4) return run(std::atoll(argv[2]), std::atoi(argv[3]));
  std::fprintf(stderr, "usage: %s export DATA PARAMS | run STEPS THREADS | export-state STATE DATA PARAMS\n", argv[0]);
  return 2;
}
