// Determinism: the same small random packing (1100 spheres, several reduction chunks, neighbour
// rebuilds and spatial reorders, servo-driven compression through jamming) stepped on 1 and on
// 2 OpenMP threads gives bit-identical positions, velocities, spins, contact history, energy
// ledger and event journal; so do the 2-lane SIMD and the scalar force paths. Source: DESIGN.md
// §4 (fixed-order per-body gather).
#include "support.hpp"

#include <gtest/gtest.h>

#include <graintrace/core/rng.hpp>

#include <cstring>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

namespace {

struct Outcome {
  System system;
  std::vector<ContactEvent> events;
};

// `governed`: the thread governor on, with trials and runs of a few steps, so the count
// changes every few steps between `threads` and one (off: every step on `threads`).
Outcome run(int threads, bool vector_kernel = true, const std::string& model = "hertz_mindlin", bool governed = false) {
  RandomGasOptions gas;
  gas.model = model;
  gas.count = 1100;
  gas.seed = 11;
  gas.solid_fraction = 0.35;
  Outcome out{random_gas(gas), {}};
  graintrace::Rng rng(5);
  for (Vec3& v : out.system.particles.velocity) v = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
  SimulationOptions options;
  options.threads = threads;
  options.adapt_threads = governed;
  options.thread_governor = {1, 3, 5, 7, 0.03};
  options.vector_kernel = vector_kernel;
  options.reorder_interval = 2;
  options.local_damping = 0.2;
  Simulation sim(out.system, options);
  IsotropicServo servo({100e3, 8.0 * sim.time_step(), 1.5e-4 / sim.time_step()});
  sim.set_controller(&servo);
  ContactEventRecorder recorder;
  sim.set_observer(&recorder);
  sim.step(2000);
  EXPECT_GT(sim.rebuild_count(), 5);
  if (governed) {
    const ThreadGovernor* g = sim.thread_governor();
    EXPECT_NE(g, nullptr);
    if (g != nullptr) {  // both counts ran a good share of the steps
      EXPECT_GT(g->steps_on_one(), 400);
      EXPECT_GT(g->steps_on_several(), 400);
    }
  }
  out.events = recorder.events();
  return out;
}

void expect_bit_identical(const Outcome& one, const Outcome& two) {
  const Particles& a = one.system.particles;
  const Particles& b = two.system.particles;
  EXPECT_TRUE(same_bits(a.id, b.id));
  EXPECT_TRUE(same_bits(a.position, b.position));
  EXPECT_TRUE(same_bits(a.velocity, b.velocity));
  EXPECT_TRUE(same_bits(a.angular_velocity, b.angular_velocity));
  EXPECT_TRUE(same_bits(a.force, b.force));
  EXPECT_TRUE(same_bits(one.system.contacts.first, two.system.contacts.first));
  EXPECT_TRUE(same_bits(one.system.contacts.history, two.system.contacts.history));
  EXPECT_EQ(one.system.energy.boundary_work, two.system.energy.boundary_work);
  EXPECT_EQ(one.system.energy.friction_work, two.system.energy.friction_work);
  EXPECT_EQ(one.system.energy.local_damping_work, two.system.energy.local_damping_work);
  EXPECT_EQ(one.system.cell.lattice(), two.system.cell.lattice());
  ASSERT_EQ(one.events.size(), two.events.size());
  EXPECT_GT(one.events.size(), 100u);
  bool same_events = true;
  for (std::size_t k = 0; k < one.events.size(); ++k) {
    same_events = same_events && one.events[k].first_id == two.events[k].first_id &&
                  one.events[k].second_id == two.events[k].second_id && one.events[k].kind == two.events[k].kind &&
                  one.events[k].normal_force == two.events[k].normal_force;
  }
  EXPECT_TRUE(same_events);
  std::size_t touching = 0;
  for (std::size_t k = 0; k < one.system.contacts.size(); ++k) touching += one.system.contacts.touching(k);
  EXPECT_GT(touching, 500u) << "the packing should be in contact";
}

}  // namespace

TEST(Determinism, OneAndTwoThreadsBitIdentical) { expect_bit_identical(run(1), run(2)); }

// The jager model (scalar only, a leg stack per contact) is thread-count independent too.
TEST(Determinism, JagerOneAndTwoThreadsBitIdentical) {
  expect_bit_identical(run(1, true, "jager"), run(2, true, "jager"));
}

// The 2-lane SIMD force path and the scalar path give the same bits (one evaluate over the number type).
TEST(Determinism, VectorAndScalarForcePathsBitIdentical) { expect_bit_identical(run(1, true), run(1, false)); }

// The thread governor changes the count between steps (to one and back, every few steps here):
// the bits stay those of one thread, for spheres on both force paths and for jager.
TEST(Determinism, ThreadCountChangingBetweenStepsBitIdentical) {
  expect_bit_identical(run(1), run(2, true, "hertz_mindlin", true));
  expect_bit_identical(run(1, true, "jager"), run(2, true, "jager", true));
}
