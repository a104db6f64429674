// The size distribution against its own closed forms, and samples against the distribution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "graintrace/core/error.hpp"
#include "graintrace/packing/size_distribution.hpp"

using namespace graintrace;
using packing::SizeDistribution;

TEST(SizeDistribution, GradingCurvePassesThroughTheGivenPoints) {
  const SizeDistribution d(0.075e-3, 0.165e-3, 0.28e-3);
  EXPECT_DOUBLE_EQ(d.mass_fraction_finer(0.075e-3), 0.0);
  EXPECT_DOUBLE_EQ(d.mass_fraction_finer(0.165e-3), 0.5);
  EXPECT_DOUBLE_EQ(d.mass_fraction_finer(0.28e-3), 1.0);
  EXPECT_NEAR(d.number_fraction_finer(0.28e-3), 1.0, 1e-15);
}

TEST(SizeDistribution, NumberCdfIsTheMassCurveWeightedByInverseVolume) {
  // Independent check: integrate dM/d(ln d) * d^-3 numerically (midpoint rule, 20000 steps)
  // and compare with the closed-form number CDF at several diameters; tolerance 1e-6.
  const SizeDistribution d(0.075e-3, 0.165e-3, 0.28e-3);
  const int steps = 20000;
  const double a = std::log(0.075e-3), b = std::log(0.28e-3), h = (b - a) / steps;
  std::vector<double> cumulative(steps + 1, 0.0);
  for (int k = 0; k < steps; ++k) {
    const double u = a + (k + 0.5) * h;
    const double dm = d.mass_fraction_finer(std::exp(u + h / 2)) - d.mass_fraction_finer(std::exp(u - h / 2));
    cumulative[k + 1] = cumulative[k] + dm * std::exp(-3 * u);
  }
  for (double probe : {0.09e-3, 0.12e-3, 0.165e-3, 0.2e-3, 0.25e-3}) {
    const int k = static_cast<int>(std::round((std::log(probe) - a) / h));
    EXPECT_NEAR(cumulative[k] / cumulative[steps], d.number_fraction_finer(std::exp(a + k * h)), 1e-6) << probe;
  }
}

TEST(SizeDistribution, SamplesFollowTheDistribution) {
  // Kolmogorov-Smirnov: D < 1.63 / sqrt(n) at the 1 % level for 20000 samples; mass median
  // within 2 % of D50 (its sampling spread is about 0.5 % at this n).
  const SizeDistribution d(0.075e-3, 0.165e-3, 0.28e-3);
  Rng rng(7);
  std::vector<double> samples(20000);
  for (auto& s : samples) s = d.sample(rng);
  std::sort(samples.begin(), samples.end());
  double ks = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double f = d.number_fraction_finer(samples[k]);
    ks = std::max({ks, std::abs(f - static_cast<double>(k) / samples.size()),
                   std::abs(f - static_cast<double>(k + 1) / samples.size())});
  }
  EXPECT_LT(ks, 1.63 / std::sqrt(samples.size()));
  EXPECT_GE(samples.front(), 0.075e-3);
  EXPECT_LE(samples.back(), 0.28e-3);
  EXPECT_NEAR(packing::mass_median(samples) / 0.165e-3, 1.0, 0.02);
}

TEST(SizeDistribution, EqualSpheres) {
  const SizeDistribution d(0.1e-3, 0.1e-3, 0.1e-3);
  Rng rng(1);
  EXPECT_EQ(d.sample(rng), 0.1e-3);
}

TEST(SizeDistribution, ImpossibleRangesAreRefused) {
  auto message = [](double a, double m, double b) -> std::string {
    try {
      SizeDistribution d(a, m, b);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::bad_input);
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message(0.3e-3, 0.2e-3, 0.28e-3).find("diameter_min"), std::string::npos);
  EXPECT_NE(message(-1, 0.2e-3, 0.28e-3).find("positive"), std::string::npos);
  EXPECT_NE(message(0, 0.2e-3, 0.28e-3).find("positive"), std::string::npos);
  EXPECT_NE(message(0.1e-3, 0.3e-3, 0.28e-3).find("diameter_median"), std::string::npos);
  EXPECT_NE(message(0.1e-3, 0.1e-3, 0.28e-3).find("strictly between"), std::string::npos);
}
