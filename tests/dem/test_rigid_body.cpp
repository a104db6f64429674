// Rigid-body rotation in the kernel (rigid_body.hpp), on single free bodies made of member
// spheres, run through Simulation::step exactly as in a scene (no contacts). Sources and
// tolerances:
// - torque-free asymmetric top (three distinct principal moments): |L| and the kinetic energy
//   are integrals of Euler's equations (Landau & Lifshitz, Mechanics, §37); over 1e5 steps at
//   |omega| dt = 0.01 the splitting keeps L to 1e-10 relative (it never changes L; only the
//   kernel's omega <-> L conversions round: 4e-11 measured) and the energy within 1e-5 relative
//   (2.8e-6 measured; its O(h^2) error is bounded, not drifting: the second half of the run
//   stays as close as the first);
// - torque-free symmetric top: the symmetry axis precesses about the fixed L at the rate
//   |L| / I_1 at a constant angle (Euler's closed form; Goldstein, Classical Mechanics, §5.6);
//   after 2e4 steps (about 3 precession turns) within 1e-4 rad;
// - isotropic inertia (the octahedral cluster): omega is constant and q turns by exactly
//   |omega| t about omega (exp map), to 1e-9 rad after 1e4 steps.
#include "support.hpp"

#include <graintrace/dem/rigid_body.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

namespace {

constexpr double k_size = 1.0e-4;  ///< nominal radius, m

/// One free body of `shape` at the centre of a large cell, spinning at omega.
System free_body(const geom::Shape& shape, const Vec3& omega, const Quat& q = Quat::Identity()) {
  System s;
  const double side = 20.0 * k_size;
  s.cell = geom::PeriodicCell::box(side, side, side);
  const std::int32_t species = s.shapes.add(shape);
  s.add_particle(0, species, k_size, Vec3::Constant(0.5 * side), q);
  s.particles.angular_velocity[0] = omega;
  return s;
}

/// Time step giving |omega| dt = turn (forced: well below the member spheres' critical step).
SimulationOptions spin_options(const Vec3& omega, double turn) {
  SimulationOptions o = single_thread();
  o.time_step = turn / omega.norm();
  o.force_time_step = true;
  return o;
}

Vec3 principal_moments(const System& s) {
  const geom::BodyShape& body = s.shapes.body(s.particles.species[0]);
  const double r = s.particles.radius[0];
  return body.principal_moments * (s.particles.mass[0] / body.volume * r * r);
}

}  // namespace

TEST(RigidBody, AsymmetricTopConservesMomentumAndEnergy) {
  const geom::Shape bumpy{"bumpy", {{Vec3(0.0, 0.0, 0.0), 1.0}, {Vec3(0.9, 0.0, 0.0), 0.6},
                                    {Vec3(0.0, 0.5, 0.1), 0.5}, {Vec3(0.2, 0.1, 0.7), 0.45}}};
  const Vec3 omega(3.0e5, 1.0e5, -2.0e5);
  System s = free_body(bumpy, omega, Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())));
  Simulation sim(s, spin_options(omega, 0.01));
  ASSERT_TRUE(sim.clusters());
  const Vec3 moments = principal_moments(s);
  ASSERT_LT(moments[0], moments[1]);
  ASSERT_LT(moments[1], moments[2]);
  // (Rows are re-sorted at neighbour rebuilds: read the arrays afresh, never keep references.)
  const Vec3 l0 = rigid::angular_momentum(s.particles.orientation[0], moments, s.particles.angular_velocity[0]);
  const double e0 = rigid::rotational_energy(s.particles.orientation[0], moments, s.particles.angular_velocity[0]);
  double worst_l = 0.0, worst_e_first = 0.0, worst_e_second = 0.0;
  for (int block = 0; block < 100; ++block) {
    sim.step(1000);
    const Vec3 l = rigid::angular_momentum(s.particles.orientation[0], moments, s.particles.angular_velocity[0]);
    const double e = rigid::rotational_energy(s.particles.orientation[0], moments, s.particles.angular_velocity[0]);
    worst_l = std::max(worst_l, (l - l0).norm() / l0.norm());
    (block < 50 ? worst_e_first : worst_e_second) =
        std::max(block < 50 ? worst_e_first : worst_e_second, std::abs(e - e0) / e0);
  }
  std::printf("asymmetric top, 1e5 steps at |w| dt = 0.01: |dL|/|L| = %.2e, |dE|/E = %.2e (first half) %.2e (second)\n",
              worst_l, worst_e_first, worst_e_second);
  EXPECT_LT(worst_l, 1e-10);
  EXPECT_LT(worst_e_first, 1e-5);
  EXPECT_LT(worst_e_second, 1e-5);
  EXPECT_LT(worst_e_second, 2.0 * worst_e_first + 1e-12);  // bounded, not drifting
  // The rotation is genuinely non-trivial: omega moved in the world frame.
  EXPECT_GT((s.particles.angular_velocity[0] - omega).norm(), 0.1 * omega.norm());
}

TEST(RigidBody, SymmetricTopPrecessesAsEulersClosedForm) {
  // Two overlapping spheres on the body z axis: I_1 = I_2 > I_3.
  const geom::Shape dumbbell{"dumbbell", {{Vec3(0.0, 0.0, -0.4), 1.0}, {Vec3(0.0, 0.0, 0.5), 0.8}}};
  const Vec3 omega(2.0e5, 0.5e5, 4.0e5);
  System s = free_body(dumbbell, omega);
  const Vec3 moments = principal_moments(s);
  ASSERT_EQ(moments[1], moments[2]);  // the transverse pair (ascending order: axial first)
  ASSERT_LT(moments[0], moments[1]);
  Simulation sim(s, spin_options(omega, 0.005));
  const Quat q0 = s.particles.orientation[0];
  const Vec3 axis0 = q0 * Vec3::UnitX();  // body axis 1 (the symmetry axis), world frame
  const Vec3 l = rigid::angular_momentum(q0, moments, omega);
  const std::int64_t steps = 20000;
  sim.step(steps);
  const double t = static_cast<double>(steps) * sim.time_step();
  const double precession = l.norm() / moments[1] * t;
  const Vec3 expected = Eigen::AngleAxisd(precession, l.normalized()) * axis0;
  const Vec3 axis = s.particles.orientation[0] * Vec3::UnitX();
  const double error = std::acos(std::clamp(axis.dot(expected), -1.0, 1.0));
  std::printf("symmetric top: %.2f precession turns, axis off Euler's closed form by %.2e rad\n",
              precession / (2.0 * std::numbers::pi), error);
  EXPECT_GT(precession, 2.0 * 2.0 * std::numbers::pi);
  EXPECT_LT(error, 1e-4);
  EXPECT_NEAR(axis.dot(l.normalized()), axis0.dot(l.normalized()), 1e-6);  // constant nutation angle
}

TEST(RigidBody, IsotropicClusterTurnsExactlyAboutOmega) {
  const Vec3 omega(1.0e5, -2.0e5, 0.7e5);
  System s = free_body(geom::octahedral_cluster(), omega);
  Simulation sim(s, spin_options(omega, 0.01));
  const std::int64_t steps = 10000;
  sim.step(steps);
  EXPECT_EQ(s.particles.angular_velocity[0], omega);  // isotropic and torque-free: bit for bit
  const double angle = omega.norm() * static_cast<double>(steps) * sim.time_step();
  const Quat expected(Eigen::AngleAxisd(std::fmod(angle, 2.0 * std::numbers::pi), omega.normalized()));
  EXPECT_LT(s.particles.orientation[0].angularDistance(expected), 1e-9);
}
