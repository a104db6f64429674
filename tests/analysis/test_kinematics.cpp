// Tests of the contact kinematics (kinematics.hpp) against rigid-body closed forms: pure
// rolling, a ball rolling on a plane, sliding of unequal spheres, the traces of the contact
// measured from exact rigid-sphere geometry, affine motion, periodic images and latitudes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "graintrace/analysis/kinematics.hpp"

namespace ga = graintrace::analysis;
using ga::Vec3;
using ga::Mat3;

namespace {

void expect_vec_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "got " << a.transpose() << " expected " << b.transpose();
}

// Rigid spheres in touch: contact point on the line of centres at distance R_p from p.
Vec3 contact_point(const Vec3& xp, const Vec3& xq, double rp, double rq) {
  return xp + rp / (rp + rq) * (xq - xp);
}

}  // namespace

// Two equal spheres turning like gears (dθ_q = −dθ_p, centres fixed): material points at the
// contact move together, so du_rigid = 0 exactly, while the contact traverses both surfaces:
// t ds = −ωR e2 on each (body-frame trace; closed form). Tolerance 1e-18 m on 1e-6 m motions.
TEST(Kinematics, PureRollingHasNoRigidMotionButMigrates) {
  const double R = 1e-3, w = 1e-3;
  ga::ContactStep s;
  s.center_p = Vec3::Zero();
  s.center_q = Vec3(2 * R, 0, 0);
  s.radius_p = s.radius_q = R;
  s.dtheta_p = Vec3(0, 0, w);
  s.dtheta_q = Vec3(0, 0, -w);
  s.contact_before = s.contact_after = Vec3(R, 0, 0);
  s.normal_before = s.normal_after = Vec3::UnitX();
  const auto m = ga::contact_motion(s);
  expect_vec_near(m.du_rigid, Vec3::Zero(), 1e-18);
  expect_vec_near(m.du_roll, Vec3(0, -w * R, 0), 1e-18);
  expect_vec_near(m.migration_p, Vec3(0, -w * R, 0), 1e-18);
  expect_vec_near(m.migration_q, Vec3(0, -w * R, 0), 1e-18);
  expect_vec_near(m.measured_migration_p, m.migration_p, 1e-18);
  expect_vec_near(m.measured_migration_q, m.migration_q, 1e-18);
  // Eq. 6 exactly as printed has the opposite rotation term (README: sign convention).
  s.rolling = ga::RollingConvention::as_printed;
  expect_vec_near(ga::contact_motion(s).du_roll, Vec3(0, w * R, 0), 1e-18);
}

// Ball (radius R) rolling without slip on a fixed plane (K_q = 0) by d along e1: du_rigid = 0
// and the rolling equals the distance travelled, du_roll = d e1 (closed form).
TEST(Kinematics, BallRollingOnPlane) {
  const double R = 2e-3, d = 1e-6;
  const Vec3 n(0, 0, -1);  // from the ball (p) down to the plane (q)
  const Vec3 dtheta_p(0, d / R, 0);
  const Vec3 r_p = R * n;
  const Vec3 du_c = ga::du_centers(Vec3(d, 0, 0), Vec3::Zero());
  const Vec3 rigid = ga::du_rigid(du_c, dtheta_p, Vec3::Zero(), r_p, Vec3::Zero());
  expect_vec_near(rigid, Vec3::Zero(), 1e-20);
  const Vec3 roll = ga::du_roll(ga::sphere_curvature(R, n), ga::sphere_curvature(INFINITY, n),
                                dtheta_p, Vec3::Zero(), n, rigid);
  expect_vec_near(roll, Vec3(d, 0, 0), 1e-20);
}

// Sliding without rotation: p (R=1) fixed, q (R=2) slides δ e2. Closed forms: du_rigid = δ e2,
// du_roll = (R_p − R_q)/(2(R_p + R_q)) δ e2 = −δ/6 e2, t_p ds_p = R_p/(R_p+R_q) δ e2 = δ/3 e2.
// Mid-step geometry leaves O(δ²) errors: tolerance 1e-4 δ.
TEST(Kinematics, SlidingUnequalSpheres) {
  const double delta = 1e-6;
  ga::ContactStep s;
  s.center_p = Vec3::Zero();
  s.center_q = Vec3(3, 0, 0);
  s.radius_p = 1;
  s.radius_q = 2;
  s.du_q = Vec3(0, delta, 0);
  s.contact_before = contact_point(s.center_p, s.center_q, 1, 2);
  s.contact_after = contact_point(s.center_p, s.center_q + s.du_q, 1, 2);
  s.normal_before = Vec3::UnitX();
  s.normal_after = (s.center_q + s.du_q).normalized();
  const auto m = ga::contact_motion(s);
  expect_vec_near(m.du_rigid, Vec3(0, delta, 0), 1e-4 * delta);
  expect_vec_near(m.du_roll, Vec3(0, -delta / 6, 0), 1e-4 * delta);
  expect_vec_near(m.migration_p, Vec3(0, delta / 3, 0), 1e-4 * delta);
  expect_vec_near(m.measured_migration_p, Vec3(0, delta / 3, 0), 1e-4 * delta);
  expect_vec_near(m.migration_p - m.migration_q, m.du_rigid_t, 1e-12 * delta);  // Eq. 7
}

// Independent check of Eqs. 6–8: for random rigid-sphere steps (translations and rotations of
// both bodies), the traces measured from the exact contact points before and after agree with
// t_p ds_p = du_roll + ½ du_rigid and t_q ds_q = du_roll − ½ du_rigid. Increments ~1e-6 R,
// so O(increment²) differences: tolerance 1e-4 × increment.
TEST(Kinematics, RigidTracesMatchEquations6To8) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double rp = 0.5 + 0.5 * (u(rng) + 1.0), rq = 0.5 + 0.5 * (u(rng) + 1.0);
    const Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized();
    const double eps = 1e-6;
    ga::ContactStep s;
    s.center_p = Vec3(u(rng), u(rng), u(rng));
    s.center_q = s.center_p + (rp + rq) * n;
    s.radius_p = rp;
    s.radius_q = rq;
    s.du_p = eps * Vec3(u(rng), u(rng), u(rng));
    s.du_q = eps * Vec3(u(rng), u(rng), u(rng));
    s.dtheta_p = eps * Vec3(u(rng), u(rng), u(rng));
    s.dtheta_q = eps * Vec3(u(rng), u(rng), u(rng));
    const Vec3 xp1 = s.center_p + s.du_p, xq1 = s.center_q + s.du_q;
    s.contact_before = contact_point(s.center_p, s.center_q, rp, rq);
    s.contact_after = contact_point(xp1, xq1, rp, rq);
    s.normal_before = n;
    s.normal_after = (xq1 - xp1).normalized();
    const auto m = ga::contact_motion(s);
    expect_vec_near(m.measured_migration_p, m.migration_p, 1e-4 * eps);
    expect_vec_near(m.measured_migration_q, m.migration_q, 1e-4 * eps);
  }
}

// Affine step (du = L x dt, no rotation): du_centers = du_ideal exactly, so in the ξ frame the
// normalised tangential centre motion is (1, 0); with compression along x1 and n1 > 0, ξ1
// points south (ξ1·e1 < 0), as Fig. 2c says. Tolerance 1e-12.
TEST(Kinematics, AffineMotionIsIdeal) {
  Mat3 L = Mat3::Zero();
  L.diagonal() << -1.0, 0.5, 0.5;
  const double dt = 1e-6;
  ga::ContactStep s;
  s.center_p = Vec3(0.1, 0.2, 0.3);
  const Vec3 n = Vec3(std::sin(0.7), std::cos(0.7) * 0.6, std::cos(0.7) * 0.8);
  s.center_q = s.center_p + 2.0 * n;
  s.radius_p = s.radius_q = 1.0;
  s.du_p = L * s.center_p * dt;
  s.du_q = L * s.center_q * dt;
  s.velocity_gradient = L;
  s.dt = dt;
  s.contact_before = s.contact_after = s.center_p + n;
  s.normal_before = s.normal_after = n;
  const auto m = ga::contact_motion(s);
  expect_vec_near(m.du_centers, m.du_ideal, 1e-18);
  ASSERT_TRUE(m.frame_valid);
  EXPECT_LT(m.xi1.x(), 0.0);
  EXPECT_NEAR(m.xi1.dot(n), 0.0, 1e-12);
  EXPECT_NEAR(m.xi2.dot(m.xi1), 0.0, 1e-12);
  const double mag = m.du_ideal_t.norm();
  EXPECT_NEAR(m.du_centers_t.dot(m.xi1) / mag, 1.0, 1e-9);
  EXPECT_NEAR(m.du_centers_t.dot(m.xi2) / mag, 0.0, 1e-9);
  EXPECT_NEAR(m.du_ideal_n, m.du_ideal.dot(n), 1e-20);
}

// Across a periodic boundary: q stored at x = 0.1, its image touching p at 0.9 is shifted by
// H·k = (1, 0, 0). With affine totals for the primary copies, the image's affine drift
// L·shift·dt must be added, giving du_centers = du_ideal again; the fluctuation form agrees.
TEST(Kinematics, PeriodicImageShift) {
  Mat3 L = Mat3::Zero();
  L.diagonal() << -1.0, 0.5, 0.5;
  const double dt = 1e-6;
  ga::ContactStep s;
  s.center_p = Vec3(0.9, 0.5, 0.5);
  s.center_q = Vec3(0.1 + 0.1 * std::cos(0.5), 0.5 + 0.1 * std::sin(0.5), 0.5);
  s.image_shift = Vec3(1.0, 0, 0);
  const Vec3 l = s.center_q + s.image_shift - s.center_p;
  s.radius_p = s.radius_q = 0.5 * l.norm();
  s.du_p = L * s.center_p * dt;
  s.du_q = L * s.center_q * dt;
  s.velocity_gradient = L;
  s.dt = dt;
  s.contact_before = s.contact_after = s.center_p + 0.5 * l;
  s.normal_before = s.normal_after = l.normalized();
  const auto m = ga::contact_motion(s);
  expect_vec_near(m.branch, l, 1e-15);
  expect_vec_near(m.du_centers, m.du_ideal, 1e-18);
  s.displacements_are_fluctuations = true;
  s.du_p = s.du_q = Vec3::Zero();
  expect_vec_near(ga::contact_motion(s).du_centers, m.du_ideal, 1e-18);
}

// Latitude from the x2–x3 equator: asin(|n1|); the temperate zone 20°–70° is inclusive.
TEST(Kinematics, TemperateZone) {
  const double deg = std::numbers::pi / 180.0;
  EXPECT_NEAR(ga::latitude_deg(Vec3(std::sin(45 * deg), std::cos(45 * deg), 0)), 45.0, 1e-12);
  EXPECT_NEAR(ga::latitude_deg(Vec3(-std::sin(30 * deg), 0, std::cos(30 * deg))), 30.0, 1e-12);
  EXPECT_TRUE(ga::in_temperate_zone(Vec3(std::sin(45 * deg), std::cos(45 * deg), 0)));
  EXPECT_FALSE(ga::in_temperate_zone(Vec3(1, 0, 0)));
  EXPECT_FALSE(ga::in_temperate_zone(Vec3(0, 1, 0)));
  EXPECT_FALSE(ga::in_temperate_zone(Vec3(std::sin(19.9 * deg), std::cos(19.9 * deg), 0)));
  EXPECT_TRUE(ga::in_temperate_zone(Vec3(std::sin(69.9 * deg), std::cos(69.9 * deg), 0)));
}

// Table 1 accumulator: two temperate contacts with centre motions 1 ± 2 along ξ1 (in units
// of |du_ideal,t|) give mean 1 and population std 2; a polar contact is dropped.
TEST(Kinematics, MotionStatisticsMeansAndSpread) {
  ga::MotionStatistics stats;
  auto make = [](double xi1_value, double lat_deg) {
    ga::ContactMotion m;
    const double a = lat_deg * std::numbers::pi / 180.0;
    m.normal = Vec3(std::sin(a), std::cos(a), 0);
    m.latitude_deg = lat_deg;
    m.xi1 = Vec3(-std::cos(a), std::sin(a), 0);
    m.xi2 = m.normal.cross(m.xi1);
    m.frame_valid = true;
    m.du_ideal_t = 2e-9 * m.xi1;
    m.du_centers_t = xi1_value * 2e-9 * m.xi1 + 4e-9 * m.xi2;
    return m;
  };
  EXPECT_TRUE(stats.add(make(3.0, 40.0)));
  EXPECT_TRUE(stats.add(make(-1.0, 50.0)));
  EXPECT_FALSE(stats.add(make(100.0, 85.0)));
  const auto& c = stats.stats(ga::MotionKind::centers_t);
  EXPECT_EQ(stats.accepted(), 2u);
  EXPECT_EQ(stats.outside_zone(), 1u);
  EXPECT_NEAR(c.xi1.mean(), 1.0, 1e-12);
  EXPECT_NEAR(c.xi1.standard_deviation(), 2.0, 1e-12);
  EXPECT_NEAR(c.xi2.mean(), 2.0, 1e-12);
  EXPECT_NEAR(c.xi2.standard_deviation(), 0.0, 1e-12);
  ASSERT_EQ(stats.scatter().size(), 2u);
  EXPECT_NEAR(stats.scatter()[0][0], 3.0, 1e-12);
}
