// Stress of a single contact in a cell: sigma = l (x) f / V (DESIGN.md §3, compression-
// positive), with f the Hertz force (Johnson 1985, eq. 4.23); exact to 1e-12 relative. Also
// p = tr(sigma)/3, q = sigma11 - (sigma22 + sigma33)/2 and the kernel's running contact stress.
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

TEST(Stress, OneContactGivesBranchTimesForceOverVolumeExact1e12) {
  const double r = k_radius;
  const double side = 10.0 * r;
  const geom::PeriodicCell cell = geom::PeriodicCell::box(side, 1.1 * side, 0.9 * side);
  const Vec3 n = Vec3(0.6, -0.3, 0.74).normalized();
  const double delta = 1e-4 * r;
  const Vec3 x1(0.3 * side, 0.4 * side, 0.5 * side);
  System s = two_spheres(cell, x1, x1 + (2.0 * r - delta) * n);
  Simulation sim(s, single_thread());
  sim.refresh();
  const auto c = graintrace::contact::HertzMindlinModel::prepare(s.law);
  const Vec3 l = s.particles.position[row_of(s, 1)] - s.particles.position[row_of(s, 0)];
  const double overlap = 2.0 * r - l.norm();
  const Vec3 f = graintrace::contact::HertzMindlinModel::normal_force(c, overlap, 0.5 * r) * l.normalized();
  const Mat3 expected = l * f.transpose() / cell.volume();
  const Diagnostics d = compute_diagnostics(s);
  EXPECT_LT((d.contact_stress - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((sim.contact_stress() - expected).norm(), 1e-12 * expected.norm());
  EXPECT_GT(d.contact_stress.trace(), 0.0) << "compression-positive";
  EXPECT_NEAR(d.pressure, expected.trace() / 3.0, 1e-12 * expected.norm());
  EXPECT_NEAR(d.deviator_stress, expected(0, 0) - 0.5 * (expected(1, 1) + expected(2, 2)), 1e-12 * expected.norm());
  EXPECT_EQ(d.contact_count, 1);
  EXPECT_EQ(d.rattler_count, 2);
}
