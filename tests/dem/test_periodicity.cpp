// Periodic boundaries: a touching pair straddling each of the 26 faces, edges and corners of a
// skewed, deforming cell gives the same forces, torques and motion as the same pair inside the
// cell (exact up to rounding; tolerance 1e-8 relative over 100 steps with tangential sliding,
// spin and a non-zero velocity gradient). Affine deformation: with no forces, a particle keeps
// its fractional coordinates and the separation through an image follows H H0^-1 (1e-12).
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

namespace {

Mat3 skewed(double edge) {
  Mat3 h;
  h << edge, 0.12 * edge, -0.05 * edge,
       0.0, 1.1 * edge, 0.08 * edge,
       0.04 * edge, 0.0, 0.95 * edge;
  return h;
}

Mat3 velocity_gradient() {
  Mat3 l;
  l << -20.0, 5.0, 0.0,
       3.0, 10.0, -2.0,
       0.0, 1.0, 10.0;
  return l;
}

struct PairRun {
  Vec3 force_on_second;
  Vec3 torque_on_first;
  Vec3 separation;
  Vec3 velocity_second;
};

PairRun run_pair(const Vec3& fractional_midpoint, double edge_in_radii) {
  const double r = k_radius;
  const geom::PeriodicCell cell(skewed(edge_in_radii * r));
  const Vec3 n = Vec3(0.4, 0.7, -0.3).normalized();
  const Vec3 d = (2.0 * r - 2e-4 * r) * n;
  const Vec3 mid = cell.to_cartesian(fractional_midpoint);
  System s = two_spheres(cell, cell.wrap(mid - 0.5 * d).position, cell.wrap(mid + 0.5 * d).position);
  s.cell.set_velocity_gradient(velocity_gradient());
  s.particles.velocity[0] = Vec3(0.002, -0.001, 0.0005);
  s.particles.velocity[1] = Vec3(-0.001, 0.003, 0.0);
  s.particles.angular_velocity[0] = Vec3(10.0, 0.0, -5.0);
  s.particles.angular_velocity[1] = Vec3(0.0, 20.0, 3.0);
  SimulationOptions options;
  options.threads = 1;
  options.reorder_interval = 0;
  Simulation sim(s, options);
  sim.set_time_step(1e-9);
  sim.step(100);  // 1e-7 s, well inside the contact duration (~1e-6 s)
  PairRun out;
  out.force_on_second = s.particles.force[1];
  out.torque_on_first = s.particles.torque[0];
  out.separation = s.cell.minimum_image(s.particles.position[0], s.particles.position[1]).separation;
  out.velocity_second = s.particles.velocity[1];
  return out;
}

}  // namespace

// edge 12 r: binned search (>= 3 bins per direction); edge 6 r: all-pairs minimum image.
class Periodicity : public ::testing::TestWithParam<double> {};

TEST_P(Periodicity, PairAcrossEveryFaceEdgeCornerMatchesInteriorPair1e8) {
  const double edge = GetParam();
  const PairRun inside = run_pair(Vec3(0.5, 0.5, 0.5), edge);
  ASSERT_GT(inside.force_on_second.norm(), 0.0);
  int cases = 0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        if (a == 0 && b == 0 && c == 0) continue;
        // Midpoint on the face (one nonzero), edge (two) or corner (three): the pair straddles it.
        const Vec3 m(a == 0 ? 0.5 : (a > 0 ? 1.0 : 0.0), b == 0 ? 0.5 : (b > 0 ? 1.0 : 0.0),
                     c == 0 ? 0.5 : (c > 0 ? 1.0 : 0.0));
        const PairRun across = run_pair(m, edge);
        const double f = inside.force_on_second.norm();
        EXPECT_LT((across.force_on_second - inside.force_on_second).norm(), 1e-8 * f) << "image " << a << b << c;
        EXPECT_LT((across.torque_on_first - inside.torque_on_first).norm(), 1e-8 * inside.torque_on_first.norm())
            << "image " << a << b << c;
        EXPECT_LT((across.separation - inside.separation).norm(), 1e-10 * inside.separation.norm())
            << "image " << a << b << c;
        EXPECT_LT((across.velocity_second - inside.velocity_second).norm(), 1e-8 * inside.velocity_second.norm())
            << "image " << a << b << c;
        ++cases;
      }
  EXPECT_EQ(cases, 26);
}

INSTANTIATE_TEST_SUITE_P(BinnedAndAllPairs, Periodicity, ::testing::Values(12.0, 6.0));

TEST(PeriodicAffine, AffineDeformationMovesParticlesAndImagesExact1e12) {
  const double r = k_radius;
  const geom::PeriodicCell cell(skewed(12.0 * r));
  // Two far-apart spheres across a corner (no contact): only the affine field moves them.
  const Vec3 a = cell.to_cartesian(Vec3(0.02, 0.97, 0.03));
  const Vec3 b = cell.to_cartesian(Vec3(0.9, 0.1, 0.85));
  System s = two_spheres(cell, a, b);
  s.cell.set_velocity_gradient(velocity_gradient());
  const geom::MinimumImage image0 = cell.minimum_image(a, b);
  const Mat3 h0_inverse = cell.inverse_lattice();
  SimulationOptions options;
  options.threads = 1;
  options.reorder_interval = 0;
  Simulation sim(s, options);
  sim.set_time_step(1e-8);
  sim.step(500);
  const Vec3 sa = s.cell.to_fractional(s.particles.position[0]);
  EXPECT_LT((s.cell.wrap(s.particles.position[0]).position - s.cell.to_cartesian(Vec3(0.02, 0.97, 0.03))).norm(),
            1e-12 * s.cell.lattice().norm())
      << "fractional coordinates " << sa.transpose();
  const Mat3 deformation = s.cell.lattice() * h0_inverse;
  const Vec3 separation = s.cell.minimum_image(s.particles.position[0], s.particles.position[1]).separation;
  EXPECT_LT((separation - deformation * image0.separation).norm(), 1e-12 * image0.separation.norm());
}
