// Kernel throughput: particle-steps per second on a jammed packing of 6400 spheres (radii
// uniform in [0.07, 0.095] mm, D50 ~ 0.165 mm as in the paper), Hertz-Mindlin with the paper's
// material (G 29 GPa, nu 0.15, mu 0.6), isotropically compacted to ~100 kPa by the servo
// (frictionless compaction, then mu = 0.6). The packing is cached as a raw binary file in the
// build folder so repeated runs skip the compaction. Two loadings: held (L = 0) and triaxial
// compression at constant p (servo every step), each on 1 and 2 threads.
#include <graintrace/dem/dem.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

using namespace graintrace::dem;

namespace {

constexpr std::int64_t k_count = 6400;

System compact() {
  RandomGasOptions gas;
  gas.count = k_count;
  gas.min_radius = 0.070e-3;
  gas.max_radius = 0.095e-3;
  gas.solid_fraction = 0.35;
  gas.seed = 2024;
  System system = random_gas(gas);
  system.contact_params.friction = 0.0;
  SimulationOptions options;
  options.local_damping = 0.7;
  options.threads = 1;
  Simulation sim(system, options);
  IsotropicServo servo({100e3, 8.0 * sim.time_step(), 2e-5 / sim.time_step()});
  sim.set_controller(&servo);
  int settled = 0;
  for (int k = 0; k < 400 && settled < 3; ++k) {
    sim.step(500);
    settled = std::abs(servo.relative_error()) < 0.01 ? settled + 1 : 0;
  }
  system.contact_params.friction = 0.6;
  system.cell.set_velocity_gradient(Mat3::Zero());
  const Diagnostics d = compute_diagnostics(system);
  std::fprintf(stderr, "compacted %lld spheres: p %.4g Pa, e %.4f, Z %.3f after %lld steps\n",
               static_cast<long long>(k_count), d.pressure, d.void_ratio, d.coordination,
               static_cast<long long>(system.step));
  return system;
}

void save(const System& s, const char* path) {
  std::ofstream out(path, std::ios::binary);
  const std::int64_t n = static_cast<std::int64_t>(s.particles.size());
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(s.cell.lattice().data()), 9 * sizeof(double));
  for (std::size_t b = 0; b < s.particles.size(); ++b) {
    out.write(reinterpret_cast<const char*>(&s.particles.id[b]), sizeof(std::int64_t));
    out.write(reinterpret_cast<const char*>(&s.particles.radius[b]), sizeof(double));
    out.write(reinterpret_cast<const char*>(s.particles.position[b].data()), 3 * sizeof(double));
  }
}

bool load(System& s, const char* path) {
  std::ifstream in(path, std::ios::binary);
  std::int64_t n = 0;
  if (!in.read(reinterpret_cast<char*>(&n), sizeof n) || n != k_count) return false;
  Mat3 h;
  in.read(reinterpret_cast<char*>(h.data()), 9 * sizeof(double));
  s.cell = graintrace::geom::PeriodicCell(h);
  for (std::int64_t k = 0; k < n; ++k) {
    std::int64_t id = 0;
    double r = 0.0;
    Vec3 x;
    in.read(reinterpret_cast<char*>(&id), sizeof id);
    in.read(reinterpret_cast<char*>(&r), sizeof r);
    in.read(reinterpret_cast<char*>(x.data()), 3 * sizeof(double));
    s.add_sphere(id, r, x);
  }
  return static_cast<bool>(in);
}

const System& jammed() {
  static const System system = [] {
    System s;
    if (load(s, GRAINTRACE_BENCH_CACHE)) return s;
    System c = compact();
    save(c, GRAINTRACE_BENCH_CACHE);
    return c;
  }();
  return system;
}

void run(benchmark::State& state, bool triaxial) {
  System system = jammed();
  SimulationOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.local_damping = 0.05;
  Simulation sim(system, options);
  const double dt = sim.time_step();
  TriaxialServo servo({-1e-7 / dt, 100e3, 3.0 * dt, 1e-5 / dt, true});
  if (triaxial) sim.set_controller(&servo);
  sim.step(200);  // warm up: neighbour list, first reorder, history
  const KernelTiming before = sim.timing();
  const std::int64_t rebuilds = sim.rebuild_count();
  constexpr std::int64_t k_steps = 100;
  for (auto _ : state) sim.step(k_steps);
  state.SetItemsProcessed(state.iterations() * k_steps * k_count);
  const KernelTiming& t = sim.timing();
  const double total = (t.integrate - before.integrate) + (t.neighbour - before.neighbour) +
                       (t.force - before.force) + (t.gather - before.gather);
  state.counters["force_frac"] = (t.force - before.force) / total;
  state.counters["gather_frac"] = (t.gather - before.gather) / total;
  state.counters["integrate_frac"] = (t.integrate - before.integrate) / total;
  state.counters["neigh_frac"] = (t.neighbour - before.neighbour) / total;
  state.counters["rebuilds"] = static_cast<double>(sim.rebuild_count() - rebuilds);
  state.counters["pairs_per_particle"] = static_cast<double>(system.contacts.size()) / k_count;
  state.counters["Z"] = compute_diagnostics(system).coordination;
}

void BM_HeldJammed(benchmark::State& state) { run(state, false); }
void BM_TriaxialJammed(benchmark::State& state) { run(state, true); }

}  // namespace

BENCHMARK(BM_HeldJammed)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TriaxialJammed)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
