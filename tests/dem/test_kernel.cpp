// Kernel mechanics: contact history survives neighbour rebuilds and spatial reordering;
// contact records round-trip through restore_contacts; a time step above the stable limit is
// refused unless forced; a blow-up throws numerical_failure (exit code 3) naming the step and
// the particles.
#include "support.hpp"

#include <graintrace/core/error.hpp>

#include <gtest/gtest.h>

#include <string>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

namespace {
System sheared_pair() {
  const double r = k_radius;
  const double side = 12.0 * r;
  const Vec3 x1(0.5 * side, 0.5 * side, 0.5 * side);
  System s = two_spheres(geom::PeriodicCell::box(side, side, side), x1, x1 + Vec3(2.0 * r - 1e-4 * r, 0, 0));
  s.particles.velocity[1] = Vec3(0.0, 1e-3, 0.0);  // tangential slip
  return s;
}
}  // namespace

TEST(Kernel, ContactHistorySurvivesRebuildAndReorderExact) {
  System s = sheared_pair();
  SimulationOptions options;
  options.threads = 1;
  options.reorder_interval = 1;
  Simulation sim(s, options);
  sim.set_time_step(1e-9);
  sim.step(50);
  const std::vector<ContactRecord> before = contact_records(s);
  ASSERT_EQ(before.size(), 1u);
  ASSERT_GT(before[0].tangential_force.norm(), 0.0);
  // Reverse the particle rows by hand, then rebuild: rows (0, 1) now hold ids (1, 0), so the
  // pair's roles swap relative to the ids and its vectors change sign.
  s.particles.permute({1, 0});
  for (std::size_t pr = 0; pr < s.contacts.size(); ++pr) {
    s.contacts.reverse(pr);  // the stored pair keeps its rows; reverse() flips its vectors as a role swap
    std::swap(s.contacts.torque_first[pr], s.contacts.torque_second[pr]);  // (rows themselves unchanged)
    const auto shift = image_shift(s.contacts.image[pr]);
    s.contacts.image[pr] = image_index(-shift[0], -shift[1], -shift[2]);
  }
  sim.rebuild();
  const std::vector<ContactRecord> after = contact_records(s);
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].first_id, before[0].first_id);
  EXPECT_LT((after[0].tangential_force - before[0].tangential_force).norm(), 1e-15);
  EXPECT_GT(sim.rebuild_count(), 1);
}

TEST(Kernel, ContactRecordsRoundTripThroughRestore) {
  System s = sheared_pair();
  Simulation sim(s, single_thread());
  sim.set_time_step(1e-9);
  sim.step(50);
  const std::vector<ContactRecord> records = contact_records(s);
  System copy = s;
  copy.contacts.clear();
  restore_contacts(copy, records);
  Simulation sim_copy(copy, single_thread());
  sim_copy.set_time_step(1e-9);
  sim.step(10);
  sim_copy.step(10);
  const Vec3 fa = s.particles.force[row_of(s, 1)];
  const Vec3 fb = copy.particles.force[row_of(copy, 1)];
  EXPECT_LT((fa - fb).norm(), 1e-9 * fa.norm());
}

TEST(Kernel, TimeStepAboveStableLimitRefusedUnlessForced) {
  System s = sheared_pair();
  Simulation sim(s, single_thread());
  const double critical = sim.critical_time_step();
  EXPECT_NEAR(sim.time_step(), 0.3 * critical, 1e-12 * critical);
  EXPECT_THROW(sim.set_time_step(2.0 * critical), graintrace::Error);
  EXPECT_NO_THROW(sim.set_time_step(2.0 * critical, true));
}

TEST(Kernel, BlowUpThrowsNumericalFailureNamingStepAndParticle) {
  System s = sheared_pair();
  s.particles.velocity[1] = Vec3(-50.0, 0.0, 0.0);  // ram the spheres together
  Simulation sim(s, single_thread());
  sim.set_time_step(50.0 * sim.critical_time_step(), true);
  try {
    sim.step(1000);
    FAIL() << "expected a numerical failure";
  } catch (const graintrace::Error& e) {
    EXPECT_EQ(e.code(), graintrace::ExitCode::numerical);
    const std::string what = e.what();
    EXPECT_NE(what.find("step "), std::string::npos) << what;
    EXPECT_NE(what.find("particle"), std::string::npos) << what;
  }
}
