// Kernel throughput: particle-steps per second on a jammed packing of 6400 spheres (radii
// uniform in [0.07, 0.095] mm, D50 ~ 0.165 mm as in the paper), Hertz-Mindlin with the paper's
// material (G 29 GPa, nu 0.15, mu 0.6), isotropically compacted to ~100 kPa by the servo
// (frictionless compaction, then mu = 0.6). The packing is cached as a raw binary file in the
// build folder so repeated runs skip the compaction. Two loadings: held (L = 0) and triaxial
// compression at constant p (servo every step), each on 1 and 2 threads.
#include "../common/jammed_packing.hpp"

#include <benchmark/benchmark.h>
#include <graintrace/contact/registry.hpp>

#include <string>

using namespace graintrace::dem;

namespace {

constexpr std::int64_t k_count = graintrace::bench::k_jammed_count;

const System& jammed() {
  static const System system = graintrace::bench::jammed_packing(GRAINTRACE_BENCH_CACHE);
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

// The lean paths (SimulationOptions::lean, issue 11 §3) against the full path on the held
// packing, one thread: range(0) model (0 linear, 1 hertz_mindlin, 2 jager), range(1) friction
// x 10 (0: frictionless), range(2) lean (1) or full (0). No damping, so the lean path also
// skips the damping terms.
void BM_LeanPath(benchmark::State& state) {
  System system = jammed();
  const char* models[] = {"linear", "hertz_mindlin", "jager"};
  system.set_law(graintrace::contact::make_law(models[state.range(0)],
                                               {{"friction", 0.1 * static_cast<double>(state.range(1))}}, "bench"));
  SimulationOptions options;
  options.threads = 1;
  options.lean = state.range(2) != 0;
  Simulation sim(system, options);
  sim.step(200);
  constexpr std::int64_t k_steps = 100;
  for (auto _ : state) sim.step(k_steps);
  state.SetItemsProcessed(state.iterations() * k_steps * k_count);
  state.SetLabel(std::string(models[state.range(0)]) + (state.range(1) == 0 ? " frictionless" : " mu 0.6") +
                 (state.range(2) != 0 ? ", lean" : ", full"));
}

void BM_HeldJammed(benchmark::State& state) { run(state, false); }
void BM_TriaxialJammed(benchmark::State& state) { run(state, true); }

}  // namespace

BENCHMARK(BM_HeldJammed)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TriaxialJammed)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LeanPath)
    ->ArgsProduct({{0, 1, 2}, {0, 6}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_MAIN();
