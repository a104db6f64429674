// The convergence ETA of gt-compact's progress line (issue 14 §4): extrapolated from the
// measures themselves, never a fraction of max_steps; none while a measure is not decreasing.
#include <graintrace/stages/run_loop.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using graintrace::stages::Convergence;
using graintrace::stages::ConvergenceEta;
using graintrace::stages::describe_distances;

TEST(ConvergenceEta, ExtrapolatesAnExponentialDecayToItsTolerance) {
  // error = 0.1 exp(-t / 10 s): under 1e-3 at t = 10 ln(100) s; the second measure is met.
  ConvergenceEta eta;
  for (int t = 0; t <= 20; t += 5) eta.add(t, {{"p error", 0.1 * std::exp(-t / 10.0), 1e-3}, {"Ek/Ee", 1e-5, 1e-3}});
  ASSERT_TRUE(eta.eta().has_value()) << eta.why_none();
  EXPECT_NEAR(*eta.eta(), 10 * std::log(100.0) - 20, 1e-9);
  EXPECT_EQ(eta.why_none(), "");
}

TEST(ConvergenceEta, TheSlowestMeasureSetsTheEstimate) {
  ConvergenceEta eta;
  for (int t = 0; t <= 4; ++t)
    eta.add(t, {{"a", std::exp(-t / 1.0), 1e-2}, {"b", std::exp(-t / 4.0), 1e-2}});  // b reaches it at 4 ln 100
  ASSERT_TRUE(eta.eta().has_value());
  EXPECT_NEAR(*eta.eta(), 4 * std::log(100.0) - 4, 1e-9);
}

TEST(ConvergenceEta, NoneWhileAMeasureIsNotDecreasingOrTooFewSamples) {
  ConvergenceEta eta;
  eta.add(0, {{"unbalanced", 0.5, 1e-2}});
  eta.add(1, {{"unbalanced", 0.4, 1e-2}});
  EXPECT_FALSE(eta.eta().has_value());
  EXPECT_EQ(eta.why_none(), "2 of 3 samples");
  eta.add(2, {{"unbalanced", 0.6, 1e-2}});
  eta.add(3, {{"unbalanced", 0.7, 1e-2}});
  EXPECT_FALSE(eta.eta().has_value());
  EXPECT_EQ(eta.why_none(), "unbalanced not falling by 10 % over the last 4 samples");
}

TEST(ConvergenceEta, NoneForASaturatedMeasure) {
  // The pressure error of a gas-like packing: 0.999, 0.998, 0.997 ... would extrapolate to
  // days; it falls by far less than 10 % over the window, so no estimate is given.
  ConvergenceEta eta;
  for (int t = 0; t < 5; ++t) eta.add(t, {{"p error", 0.999 - 0.001 * t, 1e-2}});
  EXPECT_FALSE(eta.eta().has_value());
  EXPECT_EQ(eta.why_none(), "p error not falling by 10 % over the last 5 samples");
}

TEST(ConvergenceEta, AllMetIsZeroAndDistancesArePrinted) {
  ConvergenceEta eta;
  for (int t = 0; t < 3; ++t) eta.add(t, {{"p error", 1e-3, 1e-2}});
  ASSERT_TRUE(eta.eta().has_value());
  EXPECT_EQ(*eta.eta(), 0.0);
  const std::vector<Convergence> m = {{"p error", 0.031, 0.01}, {"Ek/Ee", 5e-4, 1e-3}};
  EXPECT_EQ(describe_distances(m), "p error 3.10e-02 > 1e-02 (3.1x), Ek/Ee 5.00e-04 < 1e-03 met");
}
