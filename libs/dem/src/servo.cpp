// Isotropic and triaxial cell servo controllers (see servo.hpp).
#include <graintrace/dem/servo.hpp>

#include <algorithm>
#include <cmath>

namespace graintrace::dem {

namespace {
/// Strain rate that removes a stress error `excess` (Pa, positive: too much compression) with
/// stiffness `modulus` (Pa) in time tau (s), clamped to +-bound; full rate when modulus is 0.
double feedback_rate(double excess, double modulus, double tau, double bound) {
  if (!(modulus > 0.0)) return excess > 0.0 ? bound : (excess < 0.0 ? -bound : 0.0);
  return std::clamp(excess / (modulus * tau), -bound, bound);
}
}  // namespace

Mat3 IsotropicServo::velocity_gradient(const ControlInput& input) {
  const double p = input.stress.trace() / 3.0;
  relative_error_ = (p - options_.target_pressure) / options_.target_pressure;
  // Uniform rate e: volumetric rate 3e, dp = K 3e dt.
  const double rate = feedback_rate(p - options_.target_pressure, 3.0 * input.bulk_stiffness,
                                    options_.relaxation_time, options_.max_strain_rate);
  return rate * Mat3::Identity();
}

Mat3 TriaxialServo::velocity_gradient(const ControlInput& input) {
  const double p_target = options_.target_pressure;
  const double p_now = input.stress.trace() / 3.0;
  relative_error_ = (p_now - p_target) / p_target;
  // The work of the pressure error over the step just taken (the cell's L is the rate chosen at
  // the last call): -(p - p_target) dV with dV = V tr(L) dt.
  state_.error_work -= (p_now - p_target) * input.cell.volume() * input.cell.velocity_gradient().trace() * input.time_step;
  state_.error_square_sum += relative_error_ * relative_error_;
  state_.error_max = std::max(state_.error_max, std::abs(relative_error_));
  ++state_.samples;
  // First-order low-pass of the stress, exact for a signal constant over the step.
  if (!state_.primed || !(options_.filter_time > 0.0)) {
    state_.filtered_stress = input.stress;
    state_.primed = true;
  } else {
    const double a = -std::expm1(-input.time_step / options_.filter_time);
    state_.filtered_stress += a * (input.stress - state_.filtered_stress);
  }
  const Mat3& s = state_.filtered_stress;
  const double p = s.trace() / 3.0;
  const double feed_forward = -0.5 * options_.axial_strain_rate;  // no volume change
  const double bound = options_.max_lateral_rate;
  Mat3 l = Mat3::Zero();
  l(0, 0) = options_.axial_strain_rate;
  if (options_.equal_lateral_rates) {
    // Lateral rate e on two axes: volumetric rate 2e, dp = K 2e dt.
    const double modulus = 2.0 * input.bulk_stiffness;
    const double proportional = feedback_rate(p - p_target, modulus, options_.relaxation_time, bound);
    if (options_.integral_time > 0.0 && modulus > 0.0)
      state_.integral_rate = std::clamp(state_.integral_rate + proportional * input.time_step / options_.integral_time,
                                        -bound, bound);
    const double rate = feed_forward + std::clamp(proportional + state_.integral_rate, -bound, bound);
    l(1, 1) = rate;
    l(2, 2) = rate;
  } else {
    // Each lateral stress to the value that gives p = p_target; constrained modulus ~ 3K.
    const double lateral_target = 0.5 * (3.0 * p_target - s(0, 0));
    for (int a = 1; a < 3; ++a)
      l(a, a) = feed_forward +
                feedback_rate(s(a, a) - lateral_target, 3.0 * input.bulk_stiffness, options_.relaxation_time, bound);
  }
  return l;
}

double TriaxialServo::error_rms() const {
  return state_.samples > 0 ? std::sqrt(state_.error_square_sum / static_cast<double>(state_.samples)) : 0.0;
}

}  // namespace graintrace::dem
