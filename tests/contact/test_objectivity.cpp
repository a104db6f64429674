// Objectivity of the hertz_mindlin tangential history: a loaded pair rotated rigidly through
// 90 degrees in small steps keeps its normal and tangential force magnitudes (to 1e-9
// relative: the tumbling and twirling rotations are exact), and the tangential force turns
// with the pair (direction error O(step angle), tolerance 1e-3). Cases: rotation about an axis
// perpendicular to the normal (pure tumbling), about the normal (pure twirling), and a general
// axis. Source: frame indifference (Kuhn & Bagi 2004, objectivity of incremental contact laws).
#include <graintrace/contact/registry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace graintrace::contact;
using graintrace::geom::Vec3;

namespace {

struct Pair {
  Vec3 x1, x2;
};

void check_rigid_rotation(const Vec3& axis_in) {
  const ContactParams params;
  const auto c = HertzMindlinModel::prepare(params);
  const double r = 0.0825e-3;
  const double m = graintrace::geom::sphere_mass(r);
  const double delta = 4e-8;
  const Vec3 n0 = Vec3(0.3, -0.5, 0.8).normalized();
  const Vec3 l0 = (2.0 * r - delta) * n0;
  ContactHistory h;
  // Load: first touch, then a tangential displacement well below u* (no sliding).
  (void)HertzMindlinModel::evaluate(c, make_kinematics(l0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), r, r, m, m, 0.0), h);
  const Vec3 slip = n0.cross(Vec3(1, 0, 0)).normalized();
  const ContactOutput loaded =
      HertzMindlinModel::evaluate(c, make_kinematics(l0, slip, Vec3::Zero(), Vec3::Zero(), r, r, m, m, 2e-10), h);
  ASSERT_FALSE(loaded.sliding);
  const Vec3 ft0 = h.tangential_force;
  ASSERT_GT(ft0.norm(), 0.0);

  const Vec3 axis = axis_in.normalized();
  const int steps = 2000;
  const double omega = 1.0;                               // rad/s
  const double dt = 0.5 * std::numbers::pi / omega / steps; // 90 degrees in total
  const Vec3 spin = omega * axis;
  ContactOutput out{};
  for (int k = 1; k <= steps; ++k) {
    const Eigen::AngleAxisd rot(omega * dt * k, axis);
    const Vec3 l = rot * l0;
    // Rigid motion: centres move with spin x x, both bodies spin at `spin`.
    out = HertzMindlinModel::evaluate(c, make_kinematics(l, spin.cross(l), spin, spin, r, r, m, m, dt), h);
  }
  const Eigen::AngleAxisd total(0.5 * std::numbers::pi, axis);
  EXPECT_NEAR(out.normal_force, loaded.normal_force, 1e-9 * loaded.normal_force);
  EXPECT_NEAR(h.tangential_force.norm(), ft0.norm(), 1e-9 * ft0.norm());
  EXPECT_LT((h.tangential_force - total * ft0).norm(), 1e-3 * ft0.norm());
}

}  // namespace

TEST(Objectivity, RigidRotationPerpendicularToNormalKeepsForces1e9) {
  check_rigid_rotation(Vec3(0.3, -0.5, 0.8).cross(Vec3(0, 0, 1)));
}

TEST(Objectivity, RigidRotationAboutNormalKeepsForces1e9) { check_rigid_rotation(Vec3(0.3, -0.5, 0.8)); }

TEST(Objectivity, RigidRotationGeneralAxisKeepsForces1e9) { check_rigid_rotation(Vec3(1.0, 2.0, -0.5)); }
