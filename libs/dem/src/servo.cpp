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
  const Mat3& s = input.stress;
  const double p_target = options_.target_pressure;
  const double p = s.trace() / 3.0;
  relative_error_ = (p - p_target) / p_target;
  const double feed_forward = -0.5 * options_.axial_strain_rate;  // no volume change
  Mat3 l = Mat3::Zero();
  l(0, 0) = options_.axial_strain_rate;
  if (options_.equal_lateral_rates) {
    // Lateral rate e on two axes: volumetric rate 2e, dp = K 2e dt.
    const double rate = feed_forward + feedback_rate(p - p_target, 2.0 * input.bulk_stiffness,
                                                     options_.relaxation_time, options_.max_lateral_rate);
    l(1, 1) = rate;
    l(2, 2) = rate;
  } else {
    // Each lateral stress to the value that gives p = p_target; constrained modulus ~ 3K.
    const double lateral_target = 0.5 * (3.0 * p_target - s(0, 0));
    for (int a = 1; a < 3; ++a) {
      l(a, a) = feed_forward + feedback_rate(s(a, a) - lateral_target, 3.0 * input.bulk_stiffness,
                                             options_.relaxation_time, options_.max_lateral_rate);
    }
  }
  return l;
}

}  // namespace graintrace::dem
