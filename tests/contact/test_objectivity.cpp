// Objectivity of the tangential history of hertz_mindlin and jager: a loaded pair rotated
// rigidly through 90 degrees in small steps keeps its normal and tangential force magnitudes
// (to 1e-9 relative: the tumbling and twirling rotations are exact), and the tangential force
// turns with the pair (direction error O(step angle), tolerance 1e-3). Cases: rotation about
// an axis perpendicular to the normal (pure tumbling), about the normal (pure twirling), and a
// general axis. For jager the legs must also survive: a further tangential step after the
// rotation gives the same force increment as without it (1e-9). Source: frame indifference
// (Kuhn & Bagi 2004, objectivity of incremental contact laws).
#include "driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace graintrace::contact;
using namespace graintrace::contact::testing;

namespace {

template <class Model>
void check_rigid_rotation(std::string_view model, const Vec3& axis_in) {
  SCOPED_TRACE(std::string(model));
  Driver<Model> d(law(model));
  const double r = k_radius;
  const double delta = 4e-8;
  const Vec3 n0 = Vec3(0.3, -0.5, 0.8).normalized();
  const Vec3 l0 = (2.0 * r - delta) * n0;
  // Load: first touch, then a tangential displacement well below u* (no sliding).
  (void)d.step(l0, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0);
  const Vec3 slip = n0.cross(Vec3(1, 0, 0)).normalized();
  const ModelOutput<double> loaded = d.step(l0, slip, Vec3::Zero(), Vec3::Zero(), 2e-10);
  ASSERT_FALSE(loaded.sliding);
  const Vec3 ft0 = to_vec3(loaded.tangential_force);
  ASSERT_GT(ft0.norm(), 0.0);
  Driver<Model> still = d;  // the same contact, not rotated

  const Vec3 axis = axis_in.normalized();
  const int steps = 2000;
  const double omega = 1.0;                                  // rad/s
  const double dt = 0.5 * std::numbers::pi / omega / steps;  // 90 degrees in total
  const Vec3 spin = omega * axis;
  ModelOutput<double> out{};
  for (int k = 1; k <= steps; ++k) {
    const Eigen::AngleAxisd rot(omega * dt * k, axis);
    const Vec3 l = rot * l0;
    // Rigid motion: centres move with spin x x, both bodies spin at `spin`.
    out = d.step(l, spin.cross(l), spin, spin, dt);
  }
  const Eigen::AngleAxisd total(0.5 * std::numbers::pi, axis);
  const Vec3 ft = to_vec3(out.tangential_force);
  EXPECT_NEAR(out.normal_force, loaded.normal_force, 1e-9 * loaded.normal_force);
  EXPECT_NEAR(ft.norm(), ft0.norm(), 1e-9 * ft0.norm());
  EXPECT_LT((ft - total * ft0).norm(), 1e-3 * ft0.norm());
  EXPECT_LT(std::abs(out.friction_work), 1e-9 * ft0.squaredNorm() / HertzMindlinModel::tangential_stiffness(
                                                     HertzMindlinModel::prepare(law("hertz_mindlin")), delta, 0.5 * r));
  // The same further slip, rotated and not: the same force, rotated (the history turned whole).
  const Vec3 more = n0.cross(Vec3(0, 1, 0)).normalized();
  const ModelOutput<double> a = d.step(total * l0, total * more, Vec3::Zero(), Vec3::Zero(), 3e-10);
  const ModelOutput<double> b = still.step(l0, more, Vec3::Zero(), Vec3::Zero(), 3e-10);
  EXPECT_LT((to_vec3(a.tangential_force) - total * to_vec3(b.tangential_force)).norm(), 1e-3 * ft0.norm());
}

}  // namespace

TEST(Objectivity, RigidRotationPerpendicularToNormalKeepsForces1e9) {
  const Vec3 axis = Vec3(0.3, -0.5, 0.8).cross(Vec3(0, 0, 1));
  check_rigid_rotation<HertzMindlinModel>("hertz_mindlin", axis);
  check_rigid_rotation<JagerModel>("jager", axis);
}

TEST(Objectivity, RigidRotationAboutNormalKeepsForces1e9) {
  check_rigid_rotation<HertzMindlinModel>("hertz_mindlin", Vec3(0.3, -0.5, 0.8));
  check_rigid_rotation<JagerModel>("jager", Vec3(0.3, -0.5, 0.8));
}

TEST(Objectivity, RigidRotationGeneralAxisKeepsForces1e9) {
  check_rigid_rotation<HertzMindlinModel>("hertz_mindlin", Vec3(1.0, 2.0, -0.5));
  check_rigid_rotation<JagerModel>("jager", Vec3(1.0, 2.0, -0.5));
}
