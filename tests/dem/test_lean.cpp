// The kernel's lean paths (SimulationOptions::lean, strong_events; issue 11 §3) against its
// full path on the same scene: a random gas of 700 spheres driven through jamming by the
// isotropic servo, with random initial velocities, neighbour rebuilds and contacts made and
// broken. Source of the expectation: the lean paths skip only work whose result is exactly
// zero or unused (contact/frictionless.hpp, contact/damping.hpp), so the quantities they keep
// must carry the same bits; where the full path leaves a rounding residue instead of an exact
// zero (jager's fully slipped springs at mu = 0), the tolerance is stated.
#include "support.hpp"

#include <gtest/gtest.h>

#include <graintrace/core/rng.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

namespace {

struct Outcome {
  System system;
  std::vector<ContactEvent> events;
};

struct Case {
  std::string model = "hertz_mindlin";
  double friction = 0.6;
  bool lean = true;
  bool strong_events = true;
  std::int64_t steps = 1500;
};

System scene(const std::string& model, double friction) {
  RandomGasOptions gas;
  gas.model = model;
  gas.count = 700;
  gas.seed = 23;
  gas.solid_fraction = 0.36;
  System system = random_gas(gas);
  system.law.values["friction"] = friction;
  graintrace::Rng rng(7);
  for (Vec3& v : system.particles.velocity) v = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
  return system;
}

Outcome run(const Case& c) {
  Outcome out{scene(c.model, c.friction), {}};
  SimulationOptions options = single_thread();
  options.lean = c.lean;
  options.strong_events = c.strong_events;
  options.reorder_interval = 2;
  Simulation sim(out.system, options);
  IsotropicServo servo({100e3, 8.0 * sim.time_step(), 1.5e-4 / sim.time_step()});
  sim.set_controller(&servo);
  ContactEventRecorder recorder;
  sim.set_observer(&recorder);
  sim.step(c.steps);
  EXPECT_GT(sim.rebuild_count(), 3);
  out.events = recorder.events();
  return out;
}

bool same_event(const ContactEvent& a, const ContactEvent& b) {
  return a.kind == b.kind && a.step == b.step && a.first_id == b.first_id && a.second_id == b.second_id &&
         a.normal_force == b.normal_force;
}

/// Motion, forces, the energy ledger and the cell: the quantities every lean path keeps.
void expect_same_motion(const Outcome& lean, const Outcome& full) {
  const Particles& a = lean.system.particles;
  const Particles& b = full.system.particles;
  EXPECT_TRUE(same_bits(a.position, b.position));
  EXPECT_TRUE(same_bits(a.velocity, b.velocity));
  EXPECT_TRUE(same_bits(a.angular_velocity, b.angular_velocity));
  EXPECT_TRUE(same_bits(a.force, b.force));
  EXPECT_TRUE(same_bits(a.torque, b.torque));
  EXPECT_TRUE(same_bits(lean.system.contacts.first, full.system.contacts.first));
  EXPECT_TRUE(same_bits(lean.system.contacts.normal_force, full.system.contacts.normal_force));
  EXPECT_EQ(lean.system.energy.boundary_work, full.system.energy.boundary_work);
  EXPECT_EQ(lean.system.energy.friction_work, full.system.energy.friction_work);
  EXPECT_EQ(lean.system.energy.damping_work, full.system.energy.damping_work);
  EXPECT_EQ(lean.system.energy.rescale_work, full.system.energy.rescale_work);
  EXPECT_EQ(lean.system.cell.lattice(), full.system.cell.lattice());
  const auto& fn = lean.system.contacts.normal_force;
  EXPECT_GT(std::count_if(fn.begin(), fn.end(), [](double f) { return f > 0; }), 250) << "the packing should be in contact";
}

void expect_same_events(const std::vector<ContactEvent>& a, const std::vector<ContactEvent>& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 100u);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), same_event));
}

}  // namespace

// Frictionless: the incremental models' full path caps the trial force at mu f_n = 0 every
// step; the lean path runs their normal law alone and carries no history (the records stay 0).
TEST(Lean, FrictionlessIncrementalModelsRunTheNormalLawAloneWithTheFullPathsBits) {
  for (const std::string model : {"linear", "hertz_mindlin"}) {
    SCOPED_TRACE(model);
    const Outcome lean = run({model, 0.0, true});
    const Outcome full = run({model, 0.0, false});
    expect_same_motion(lean, full);
    expect_same_events(lean.events, full.events);
    const auto& h = lean.system.contacts.history;
    EXPECT_TRUE(std::all_of(h.begin(), h.end(), [](double x) { return x == 0.0; })) << "the lean path carries no history";
    const auto& hf = full.system.contacts.history;
    EXPECT_TRUE(std::all_of(hf.begin(), hf.end(), [](double x) { return x == 0.0; }))
        << "the full path's stored force is zero too (what the lean path relies on)";
  }
}

// jager at mu = 0 slips every spring fully; its force from the leg integrals then leaves a
// rounding residue (2 sqrt(delta) S - I1 with I1 = 2 S delta / sqrt(delta)), about 1e-16 of
// |k_t S|, where the lean path gives exactly 0. Over 300 steps the motions agree to 1e-12 of
// the radius; the normal forces to 1e-9 relative.
TEST(Lean, FrictionlessJagerAgreesWithItsFullPathToRounding) {
  const Outcome lean = run({"jager", 0.0, true, true, 300});
  const Outcome full = run({"jager", 0.0, false, true, 300});
  const Particles& a = lean.system.particles;
  const Particles& b = full.system.particles;
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a.position[k] - b.position[k]).norm());
  EXPECT_LT(worst, 1e-12 * k_radius);
  const auto& fa = lean.system.contacts.normal_force;
  const auto& fb = full.system.contacts.normal_force;
  ASSERT_EQ(fa.size(), fb.size());
  std::size_t touching = 0;
  for (std::size_t k = 0; k < fa.size(); ++k) {
    if (fb[k] > 0) {
      ++touching;
      EXPECT_NEAR(fa[k], fb[k], 1e-9 * fb[k]);
    }
  }
  EXPECT_GT(touching, 250u);
  const auto& h = lean.system.contacts.history;
  EXPECT_TRUE(std::all_of(h.begin(), h.end(), [](double x) { return x == 0.0; }));
}

// Damping off: the full path evaluates the viscous, local and body terms with ratios 0.
TEST(Lean, UndampedSceneEvaluatesNoDampingTermsWithTheFullPathsBits) {
  for (const std::string model : {"hertz_mindlin", "jager"}) {
    SCOPED_TRACE(model);
    const Outcome lean = run({model, 0.6, true, true, 800});
    const Outcome full = run({model, 0.6, false, true, 800});
    expect_same_motion(lean, full);
    expect_same_events(lean.events, full.events);
    EXPECT_TRUE(same_bits(lean.system.contacts.history, full.system.contacts.history));
    EXPECT_GT(lean.system.energy.friction_work, 0.0);
  }
}

// No strong/weak crossings asked for: the same creations and breaks, in the same order, and
// the same motion.
TEST(Lean, WithoutStrongEventsTheCreationsAndBreaksAreTheFullJournals) {
  const Outcome lean = run({"hertz_mindlin", 0.6, true, false, 800});
  const Outcome full = run({"hertz_mindlin", 0.6, true, true, 800});
  expect_same_motion(lean, full);
  std::vector<ContactEvent> kept;
  std::size_t crossings = 0;
  for (const ContactEvent& e : full.events) {
    if (e.kind == ContactEventKind::created || e.kind == ContactEventKind::broken) {
      kept.push_back(e);
    } else {
      ++crossings;
    }
  }
  EXPECT_GT(crossings, 100u);
  expect_same_events(lean.events, kept);
}

// A scene that turns frictionless and back: the lean path zeroes the records (no history);
// jager reads a zeroed record of a touching contact as unstressed springs over [0, delta],
// which is the state its full path reaches by slipping them all. The tangential forces one
// step after friction returns agree to 1e-9 of mu f_n; hertz_mindlin keeps its bits.
TEST(Lean, FrictionRestoredAfterAFrictionlessStretchStartsFromUnstressedSprings) {
  for (const std::string model : {"hertz_mindlin", "jager"}) {
    SCOPED_TRACE(model);
    std::vector<System> systems;
    for (const bool lean_path : {true, false}) {
      System system = scene(model, 0.6);
      SimulationOptions options = single_thread();
      options.lean = lean_path;
      Simulation sim(system, options);
      IsotropicServo servo({100e3, 8.0 * sim.time_step(), 1.5e-4 / sim.time_step()});
      sim.set_controller(&servo);
      sim.step(600);
      system.law.values["friction"] = 0.0;
      sim.step(100);
      system.law.values["friction"] = 0.6;
      sim.step(1);
      systems.push_back(std::move(system));
    }
    const ContactStore& a = systems[0].contacts;
    const ContactStore& b = systems[1].contacts;
    ASSERT_EQ(a.size(), b.size());
    if (model == "hertz_mindlin") {
      EXPECT_TRUE(same_bits(a.force, b.force));
      EXPECT_TRUE(same_bits(systems[0].particles.position, systems[1].particles.position));
      continue;
    }
    std::size_t touching = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (!(b.normal_force[k] > 0)) continue;
      ++touching;
      const Vec3 ta = a.force[k] - a.normal_force[k] * a.normal[k];
      const Vec3 tb = b.force[k] - b.normal_force[k] * b.normal[k];
      EXPECT_LE((ta - tb).norm(), 1e-9 * 0.6 * b.normal_force[k]) << "contact " << k;
    }
    EXPECT_GT(touching, 250u);
  }
}
