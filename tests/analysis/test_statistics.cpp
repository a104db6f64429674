// Tests of the statistics toolkit (statistics.hpp) against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "graintrace/analysis/statistics.hpp"
#include "graintrace/core/error.hpp"

namespace ga = graintrace::analysis;

// Hand-computed: mean 2.5, median 2.5 (even count), population std sqrt(1.25).
TEST(Statistics, MeanMedianStd) {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(ga::mean(v), 2.5);
  EXPECT_DOUBLE_EQ(ga::median(v), 2.5);
  EXPECT_DOUBLE_EQ(ga::standard_deviation(v), std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(ga::standard_deviation(v, 1), std::sqrt(5.0 / 3.0));
  const std::vector<double> odd = {5.0, 1.0, 9.0};
  EXPECT_DOUBLE_EQ(ga::median(odd), 5.0);
  EXPECT_TRUE(std::isnan(ga::mean(std::vector<double>{})));
}

// Welford accumulation split in two and merged equals the direct two-pass values (1e-12).
TEST(Statistics, RunningStatsMergeMatchesTwoPass) {
  std::vector<double> v;
  for (int k = 0; k < 101; ++k) v.push_back(std::sin(0.37 * k) * 10.0 + k * 0.01);
  ga::RunningStats a, b;
  for (int k = 0; k < 40; ++k) a.add(v[k]);
  for (int k = 40; k < 101; ++k) b.add(v[k]);
  a.merge(b);
  EXPECT_EQ(a.count(), 101u);
  EXPECT_NEAR(a.mean(), ga::mean(v), 1e-12);
  EXPECT_NEAR(a.standard_deviation(), ga::standard_deviation(v), 1e-12);
}

// Log bins: 1e-3..1 with 2 bins per decade gives 7 edges 10^(-3 + k/2).
TEST(Statistics, LogarithmicHistogram) {
  auto h = ga::Histogram::logarithmic(1e-3, 1.0, 2);
  ASSERT_EQ(h.edges().size(), 7u);
  EXPECT_NEAR(h.edges()[1], std::pow(10.0, -2.5), 1e-15);
  EXPECT_DOUBLE_EQ(h.edges().back(), 1.0);
  h.add(2e-3);   // bin 0 [1e-3, 3.16e-3)
  h.add(5e-2);   // bin 3 [3.16e-2, 1e-1)
  h.add(1.0);    // last edge goes to the last bin
  h.add(1e-4);   // underflow
  h.add(std::nan(""));
  EXPECT_EQ(h.counts()[0], 1.0);
  EXPECT_EQ(h.counts()[3], 1.0);
  EXPECT_EQ(h.counts()[5], 1.0);
  EXPECT_EQ(h.underflow(), 1.0);
  EXPECT_EQ(h.invalid(), 1.0);
  const auto d = h.density();
  EXPECT_NEAR(d[0], 1.0 / (5.0 * (h.edges()[1] - h.edges()[0])), 1e-9);
}

// Mid-ranks: ties share the mean of the ranks they span.
TEST(Statistics, MidRanks) {
  const std::vector<double> v = {10.0, 20.0, 20.0, 5.0, 20.0};
  const auto r = ga::mid_ranks(v);
  EXPECT_EQ(r, (std::vector<double>{2.0, 4.0, 4.0, 1.0, 4.0}));
}

// Hand computation with ties: x ranks (1, 2.5, 2.5, 4, 5), y ranks (2, 1, 3.5, 3.5, 5);
// Pearson of ranks = 7.25 / 9.5. The no-ties shortcut 1 − 6Σd²/(n(n²−1)) would give 0.775.
TEST(Statistics, SpearmanWithTiesHandComputed) {
  const std::vector<double> x = {1.0, 2.0, 2.0, 3.0, 4.0};
  const std::vector<double> y = {2.0, 1.0, 3.0, 3.0, 5.0};
  EXPECT_NEAR(ga::spearman(x, y), 7.25 / 9.5, 1e-14);
  EXPECT_NEAR(ga::spearman(x, x), 1.0, 1e-14);
  const std::vector<double> rev = {5.0, 4.0, 3.0, 2.0, 1.0};
  const std::vector<double> inc = {1.0, 2.0, 3.0, 4.0, 5.0};
  EXPECT_NEAR(ga::spearman(inc, rev), -1.0, 1e-14);
  EXPECT_THROW((void)ga::spearman(x, std::vector<double>{1.0}), graintrace::Error);
}
