// Cluster-step versus sphere-step (see CMakeLists.txt). For each shape: a random gas of N
// particles (nominal radii uniform in [0.07, 0.095] mm; clusters: Kuhn's octahedral 7-sphere
// cluster scaled by that radius), Hertz-Mindlin with the paper's material, squeezed by the
// isotropic servo (at most 2e-4 strain per step, p target 100 kPa) until the coordination reaches
// `z_target` or `max_steps` pass, then `timed` steps held at that state (L = 0, local damping
// 0.05), timed with wall clock and process CPU clock.
#include <graintrace/dem/dem.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

using namespace graintrace;
using namespace graintrace::dem;

namespace {

struct Result {
  double wall_per_step = 0.0, cpu_per_step = 0.0;  // s
  double pairs_per_particle = 0.0, contacts_per_particle = 0.0, dt = 0.0;
  KernelTiming timing;
};

Result measure(const geom::Shape& shape, std::int64_t count, std::int64_t timed, double z_target, int threads) {
  RandomGasOptions gas;
  gas.count = count;
  gas.min_radius = 0.070e-3;
  gas.max_radius = 0.095e-3;
  gas.solid_fraction = shape.is_sphere() ? 0.35 : 0.3;
  gas.seed = 2024;
  gas.shape = shape;
  System system = random_gas(gas);
  SimulationOptions options;
  options.threads = threads;
  options.local_damping = 0.3;
  Simulation sim(system, options);
  const double dt = sim.time_step();
  IsotropicServo servo({100e3, 8.0 * dt, 2e-4 / dt});
  sim.set_controller(&servo);
  for (int k = 0; k < 100; ++k) {
    sim.step(100);
    if (compute_diagnostics(system).coordination >= z_target) break;
  }
  sim.set_controller(nullptr);
  system.cell.set_velocity_gradient(Mat3::Zero());
  sim.step(100);
  const KernelTiming before = sim.timing();
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  sim.step(timed);
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  Result r;
  r.wall_per_step = wall / static_cast<double>(timed);
  r.cpu_per_step = cpu / static_cast<double>(timed);
  r.pairs_per_particle = static_cast<double>(system.contacts.size()) / static_cast<double>(count);
  r.contacts_per_particle = compute_diagnostics(system).coordination;
  r.dt = dt;
  const KernelTiming& t = sim.timing();
  r.timing = {t.integrate - before.integrate, t.neighbour - before.neighbour, t.force - before.force,
              t.gather - before.gather};
  return r;
}

void print(const char* name, const Result& r, std::int64_t count) {
  const double total = r.timing.integrate + r.timing.neighbour + r.timing.force + r.timing.gather;
  std::printf("%-9s wall %8.3f ms/step  cpu %8.3f ms/step  %7.3f us cpu/particle-step  dt %.3e s  "
              "listed pairs/particle %.2f  contacts per particle (2C/N) %.2f  split integrate %.2f neighbour %.2f "
              "force %.2f gather %.2f\n",
              name, 1e3 * r.wall_per_step, 1e3 * r.cpu_per_step, 1e6 * r.cpu_per_step / static_cast<double>(count),
              r.dt, r.pairs_per_particle, r.contacts_per_particle, r.timing.integrate / total,
              r.timing.neighbour / total, r.timing.force / total, r.timing.gather / total);
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t count = argc > 1 ? std::atoll(argv[1]) : 1000;
  const std::int64_t timed = argc > 2 ? std::atoll(argv[2]) : 500;
  const double z_target = argc > 3 ? std::atof(argv[3]) : 4.0;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 1;
  std::printf("%lld particles, %lld timed steps, squeezed to 2C/N >= %.1f, %d thread(s)\n",
              static_cast<long long>(count), static_cast<long long>(timed), z_target, threads);
  const Result spheres = measure(geom::sphere_shape(), count, timed, z_target, threads);
  print("spheres", spheres, count);
  const Result clusters = measure(geom::octahedral_cluster(), count, timed, z_target, threads);
  print("clusters", clusters, count);
  std::printf("cluster-step / sphere-step (cpu, same N): %.2f; per unit simulated time (dt ratio %.2f): %.2f\n",
              clusters.cpu_per_step / spheres.cpu_per_step, spheres.dt / clusters.dt,
              clusters.cpu_per_step / spheres.cpu_per_step * spheres.dt / clusters.dt);
  return 0;
}
