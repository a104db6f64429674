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
