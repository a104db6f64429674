// Particle-size distribution for generated packings.
//
// The paper gives only the range (0.075-0.28 mm) and the median D50 = 0.165 mm. We read D50
// as geotechnical practice does, by mass (the sieve size 50 % of the mass passes), and take
// the grading curve -- mass fraction finer against log diameter -- as straight between
// (d_min, 0), (D50, 0.5) and (d_max, 1): the simplest curve through the three given points,
// and the usual way a poorly graded sand's curve is idealised. By number this is
// n(ln d) ~ g(ln d) d^-3 on each branch, which has a closed-form inverse CDF, so sampling is
// exact. d_min = D50 = d_max gives equal spheres.
#pragma once
#include <vector>

#include "graintrace/core/rng.hpp"

namespace graintrace::packing {

class SizeDistribution {
 public:
  /// Diameters in m; throws bad_input unless 0 < d_min <= median <= d_max and either all three
  /// are equal or d_min < median < d_max.
  SizeDistribution(double d_min, double median, double d_max);
  /// One diameter drawn by number, m.
  [[nodiscard]] double sample(Rng& rng) const;
  /// Fraction of mass in particles finer than d (the grading curve).
  [[nodiscard]] double mass_fraction_finer(double d) const;
  /// Fraction of particles (by number) finer than d.
  [[nodiscard]] double number_fraction_finer(double d) const;
  [[nodiscard]] double d_min() const { return d_min_; }
  [[nodiscard]] double median() const { return median_; }
  [[nodiscard]] double d_max() const { return d_max_; }
  /// Name recorded in provenance.
  [[nodiscard]] static const char* name() { return "log-linear grading by mass through (d_min,0), (D50,0.5), (d_max,1)"; }

 private:
  double d_min_, median_, d_max_;
  double lower_number_weight_ = 1;  ///< fraction of particles (by number) on the lower branch
};

/// Diameter at which the cumulative mass of `diameters` reaches half (linear in the sorted list).
[[nodiscard]] double mass_median(std::vector<double> diameters);

}  // namespace graintrace::packing
