#include "graintrace/packing/size_distribution.hpp"

#include <algorithm>
#include <cmath>

#include "graintrace/core/error.hpp"
#include "graintrace/core/params.hpp"

namespace graintrace::packing {

namespace {
// Integral of d^-3 over ln d from a to b: (a^-3 - b^-3) / 3.
double inverse_cube_integral(double a, double b) { return (1 / (a * a * a) - 1 / (b * b * b)) / 3; }
// Inverse CDF of n(ln d) ~ d^-3 on [a, b] at probability u.
double sample_branch(double a, double b, double u) {
  const double ia = 1 / (a * a * a), ib = 1 / (b * b * b);
  return std::cbrt(1 / (ia - u * (ia - ib)));
}
}  // namespace

SizeDistribution::SizeDistribution(double d_min, double median, double d_max)
    : d_min_(d_min), median_(median), d_max_(d_max) {
  if (!(d_min > 0)) throw bad_input("key 'diameter_min': must be positive, found " + format_real(d_min));
  if (!(d_min <= d_max))
    throw bad_input("key 'diameter_min': must not exceed diameter_max (" + format_real(d_min) + " > " +
                    format_real(d_max) + ")");
  if (!(median >= d_min && median <= d_max))
    throw bad_input("key 'diameter_median': " + format_real(median) + " lies outside [diameter_min, diameter_max]");
  const bool equal = d_min == d_max;
  if (!equal && (median == d_min || median == d_max))
    throw bad_input("key 'diameter_median': must lie strictly between diameter_min and diameter_max "
                    "(or all three equal, for equal spheres)");
  if (!equal) {
    const double lower = 0.5 / std::log(median / d_min) * inverse_cube_integral(d_min, median);
    const double upper = 0.5 / std::log(d_max / median) * inverse_cube_integral(median, d_max);
    lower_number_weight_ = lower / (lower + upper);
  }
}

double SizeDistribution::sample(Rng& rng) const {
  if (d_min_ == d_max_) return d_min_;
  const double branch = rng.uniform();
  const double u = rng.uniform();
  return branch < lower_number_weight_ ? sample_branch(d_min_, median_, u) : sample_branch(median_, d_max_, u);
}

double SizeDistribution::mass_fraction_finer(double d) const {
  if (d <= d_min_) return d_min_ == d_max_ && d >= d_min_ ? 1.0 : 0.0;
  if (d >= d_max_) return 1.0;
  if (d <= median_) return 0.5 * std::log(d / d_min_) / std::log(median_ / d_min_);
  return 0.5 + 0.5 * std::log(d / median_) / std::log(d_max_ / median_);
}

double SizeDistribution::number_fraction_finer(double d) const {
  if (d <= d_min_) return d_min_ == d_max_ && d >= d_min_ ? 1.0 : 0.0;
  if (d >= d_max_) return 1.0;
  if (d <= median_)
    return lower_number_weight_ * inverse_cube_integral(d_min_, d) / inverse_cube_integral(d_min_, median_);
  return lower_number_weight_ +
         (1 - lower_number_weight_) * inverse_cube_integral(median_, d) / inverse_cube_integral(median_, d_max_);
}

double mass_median(std::vector<double> diameters) {
  if (diameters.empty()) return 0;
  std::sort(diameters.begin(), diameters.end());
  double total = 0;
  for (double d : diameters) total += d * d * d;
  double below = 0;
  for (std::size_t k = 0; k < diameters.size(); ++k) {
    const double mass = diameters[k] * diameters[k] * diameters[k];
    if (below + mass >= 0.5 * total) {
      if (k == 0) return diameters[0];
      const double t = (0.5 * total - below) / mass;  // interpolate within this particle's share
      return diameters[k - 1] + t * (diameters[k] - diameters[k - 1]);
    }
    below += mass;
  }
  return diameters.back();
}

}  // namespace graintrace::packing
