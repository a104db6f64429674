// Cell servo control on a small random packing (300 spheres, Hertz-Mindlin, paper material):
// - isotropic: the servo brings a random gas to p = 100 kPa and holds it within 1 %;
// - triaxial at constant p (paper loading: L11 < 0, L22 = L33 servo): p stays within 1 % of
//   100 kPa at every sample (each 200 steps) over 1 % axial strain, while q rises.
// Source: the controllers' specification (servo.hpp); the 1 % tolerance is the brief's.
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

namespace {
const System& packing() {
  static const System s = compacted_packing(300, 100e3, 7);
  return s;
}
}  // namespace

TEST(Servo, IsotropicConvergesToTargetPressureWithin1pct) {
  System s = packing();
  const Diagnostics d = compute_diagnostics(s);
  std::printf("isotropic: p %.4g Pa after %lld steps, e %.4f, Z %.3f (no rattlers %.3f), rattlers %lld, K/E %.2e, "
              "unbalanced %.3e\n",
              d.pressure, static_cast<long long>(d.step), d.void_ratio, d.coordination, d.coordination_no_rattlers,
              static_cast<long long>(d.rattler_count), d.kinetic_to_elastic, d.unbalanced_force_ratio);
  EXPECT_NEAR(d.pressure, 100e3, 1e3);
  EXPECT_GT(d.coordination_no_rattlers, 4.0);
  // Hold: continue under the servo and stay within 1 %.
  SimulationOptions options;
  options.local_damping = 0.7;
  options.threads = 1;
  Simulation sim(s, options);
  IsotropicServo servo({100e3, 8.0 * sim.time_step(), 2e-5 / sim.time_step()});
  sim.set_controller(&servo);
  for (int k = 0; k < 10; ++k) {
    sim.step(200);
    EXPECT_NEAR(compute_diagnostics(s).pressure, 100e3, 1e3) << "sample " << k;
  }
}

TEST(Servo, TriaxialHoldsMeanStressWithin1pctWhileStraining) {
  System s = packing();
  SimulationOptions options;
  options.local_damping = 0.3;
  options.threads = 1;
  Simulation sim(s, options);
  const double dt = sim.time_step();
  const double axial_rate = -1e-6 / dt;  // 1e-6 strain per step
  TriaxialServo servo({axial_rate, 100e3, 3.0 * dt, 1e-5 / dt, true});
  sim.set_controller(&servo);
  const double h0 = s.cell.lattice()(0, 0);
  double max_error = 0.0;
  double q_end = 0.0;
  int samples = 0;
  while (std::log(s.cell.lattice()(0, 0) / h0) > -0.01) {
    sim.step(200);
    const Diagnostics d = compute_diagnostics(s);
    max_error = std::max(max_error, std::abs(d.pressure / 100e3 - 1.0));
    q_end = d.deviator_stress;
    ++samples;
  }
  const Diagnostics d = compute_diagnostics(s);
  std::printf("triaxial: %d samples over 1%% axial strain, max |p/p0 - 1| %.3e, q/p %.3f, L22 %.3g L33 %.3g, "
              "energy balance error %.3e (rel), sliding fraction %.3f\n",
              samples, max_error, q_end / d.pressure, s.cell.velocity_gradient()(1, 1),
              s.cell.velocity_gradient()(2, 2), d.relative_energy_error, d.sliding_fraction);
  std::printf("triaxial kernel: %lld steps, %lld rebuilds, integrate %.3f s, neighbour %.3f s, force %.3f s, gather %.3f s\n",
              static_cast<long long>(d.step), static_cast<long long>(sim.rebuild_count()), sim.timing().integrate,
              sim.timing().neighbour, sim.timing().force, sim.timing().gather);
  EXPECT_LT(max_error, 0.01);
  EXPECT_GT(q_end, 0.0);
  EXPECT_DOUBLE_EQ(s.cell.velocity_gradient()(1, 1), s.cell.velocity_gradient()(2, 2));
}

// The servo's loop against a model plant with a closed form (no particles): the mean stress
// of a packing of real stiffness K_r = g K (K the affine estimate the servo is given) under a
// lateral rate r and a dilatancy rate d (the volume rate it would take at constant p) obeys
// dp/dt = 2 K_r (d - (r - r_ff)) (two lateral axes; the feed-forward r_ff = -L11/2 keeps the
// volume). Proportional control settles where the feedback
// cancels d: its steady error is p - p_t = 2 K tau d (servo.hpp). The integral term removes it.
// Tolerances: 1e-3 relative on the proportional offset (the run is 40 closed-loop times long),
// 1e-6 of p_t on the PI error.
namespace {
struct PlantRun {
  double final_error;  ///< p - p_t at the end, Pa
  TriaxialServo::State state;
};
PlantRun run_plant(double filter_time, double integral_time) {
  const double p_t = 1e5, k_affine = 2e8, g = 0.3, tau = 2e-6, dt = 1e-8, d = 0.5, axial = -10.0;
  TriaxialServo servo({axial, p_t, tau, 100.0, true, filter_time, integral_time});
  graintrace::geom::PeriodicCell cell(graintrace::geom::Mat3::Identity() * 1e-3);
  double p = p_t;
  for (int k = 0; k < 300000; ++k) {
    const graintrace::geom::Mat3 stress = p * graintrace::geom::Mat3::Identity();
    const graintrace::geom::Mat3 l = servo.velocity_gradient({cell, stress, k_affine, k * dt, k, dt});
    cell.set_velocity_gradient(l);
    p += 2.0 * g * k_affine * (d - (l(1, 1) + 0.5 * axial)) * dt;
  }
  return {p - p_t, servo.state()};
}
}  // namespace

TEST(Servo, ProportionalOffsetMatchesTheClosedFormAndTheIntegralTermRemovesIt) {
  const double offset = 2 * 2e8 * 2e-6 * 0.5;  // 2 K tau d = 400 Pa
  EXPECT_NEAR(run_plant(0.0, 0.0).final_error, offset, 1e-3 * offset);
  EXPECT_NEAR(run_plant(0.0, 2e-5).final_error, 0.0, 1e-6 * 1e5);
  EXPECT_NEAR(run_plant(1e-6, 2e-5).final_error, 0.0, 1e-6 * 1e5) << "with the stress filter";
}

TEST(Servo, PressureErrorWorkIsMinusTheErrorTimesTheVolumeChange) {
  // A constant stress 1 % above the target and a constant cell rate: after n steps,
  // W = -n (p - p_t) V tr(L) dt exactly (V constant: the cell is never advanced here).
  const double p_t = 1e5, dt = 1e-8;
  TriaxialServo servo({-10.0, p_t, 2e-6, 100.0, true, 0.0, 0.0});
  graintrace::geom::PeriodicCell cell(graintrace::geom::Mat3::Identity() * 1e-3);
  graintrace::geom::Mat3 l = graintrace::geom::Mat3::Zero();
  l(0, 0) = -10.0, l(1, 1) = 4.0, l(2, 2) = 4.0;
  cell.set_velocity_gradient(l);
  const graintrace::geom::Mat3 stress = 1.01 * p_t * graintrace::geom::Mat3::Identity();
  for (int k = 0; k < 1000; ++k) (void)servo.velocity_gradient({cell, stress, 2e8, k * dt, k, dt});
  const double expected = -1000 * 0.01 * p_t * cell.volume() * (-2.0) * dt;
  EXPECT_NEAR(servo.state().error_work, expected, 1e-12 * std::abs(expected));
  EXPECT_NEAR(servo.error_rms(), 0.01, 1e-12);
  EXPECT_NEAR(servo.state().error_max, 0.01, 1e-12);
}
