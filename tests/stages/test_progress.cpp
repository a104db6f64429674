// The convergence ETA of gt-compact's progress line (issue 14 §4): extrapolated from the
// measures themselves (a power-law decay in the steps since the phase began), never a
// fraction of max_steps; none while a measure is not decreasing. The expected values are the
// closed-form crossing of each synthetic decay with its tolerance.
#include <graintrace/stages/run_loop.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

using graintrace::stages::Convergence;
using graintrace::stages::ConvergenceEta;
using graintrace::stages::describe_distances;

// value = a (n / 1000)^-b: under tolerance t at n = 1000 (a / t)^(1/b).
double power_law(double a, double b, std::int64_t n) { return a * std::pow(static_cast<double>(n) / 1000.0, -b); }

TEST(ConvergenceEta, ExtrapolatesAPowerLawDecayToItsTolerance) {
  // Ek/Ee = 0.1 (n/1000)^-1.5 (the paper scene's relaxation, see run_loop.hpp): under 1e-4 at
  // n = 1000 * 1000^(2/3) = 1e5. Samples every 1000 steps to 2e4 at 0.01 s a step.
  ConvergenceEta eta;
  for (std::int64_t n = 1000; n <= 20000; n += 1000)
    eta.add(n, 0.01 * static_cast<double>(n), {{"Ek/Ee", power_law(0.1, 1.5, n), 1e-4}, {"p error", 1e-5, 1e-2}});
  ASSERT_TRUE(eta.steps_left().has_value()) << eta.why_none();
  EXPECT_NEAR(*eta.steps_left(), 1e5 - 2e4, 1e-6 * 1e5);
  EXPECT_NEAR(*eta.seconds_per_step(), 0.01, 1e-12);
  EXPECT_NEAR(*eta.eta(), 800.0, 1e-6 * 800);
  EXPECT_EQ(eta.why_none(), "");
}

TEST(ConvergenceEta, ThePhaseStartsAtRestartAndTheRateIsTheRecentOne) {
  // A first phase decaying fast, then a restart at step 50000 (a friction change) and a slower
  // decay 0.05 ((n - 50000)/1000)^-1 under 1e-3 at n - 50000 = 5e4; the machine slowed from
  // 0.01 to 0.02 s a step at the restart, and only the recent rate counts.
  ConvergenceEta eta;
  for (std::int64_t n = 1000; n <= 40000; n += 1000)
    eta.add(n, 0.01 * static_cast<double>(n), {{"Ek/Ee", power_law(0.1, 3, n), 1e-3}});
  eta.restart(50000);
  EXPECT_FALSE(eta.eta().has_value());
  EXPECT_EQ(eta.why_none(), "0 of 5 samples in this phase");
  for (std::int64_t k = 1000; k <= 10000; k += 1000)
    eta.add(50000 + k, 500 + 0.02 * static_cast<double>(k), {{"Ek/Ee", power_law(0.05, 1, k), 1e-3}});
  ASSERT_TRUE(eta.steps_left().has_value()) << eta.why_none();
  EXPECT_NEAR(*eta.steps_left(), 5e4 - 1e4, 1e-6 * 5e4);
  EXPECT_NEAR(*eta.eta(), 0.02 * 4e4, 1e-6 * 800);
}

TEST(ConvergenceEta, TheSlowestMeasureSetsTheEstimate) {
  ConvergenceEta eta;
  for (std::int64_t n = 1000; n <= 9000; n += 1000)  // a: 1e-2 at n = 1e4; b: 1e-2 at n = 1e5
    eta.add(n, static_cast<double>(n), {{"a", power_law(1, 2, n), 1e-2}, {"b", power_law(0.1, 0.5, n), 1e-2}});
  ASSERT_TRUE(eta.steps_left().has_value()) << eta.why_none();
  EXPECT_NEAR(*eta.steps_left(), 1e5 - 9000, 1e-6 * 1e5);
}

TEST(ConvergenceEta, NoneWhileAMeasureIsNotDecreasingOrTooFewSamples) {
  // Only the later half of the phase is fitted, and it needs 5 samples: at step 8 the samples
  // at 4 to 8.
  ConvergenceEta eta;
  for (int n = 1; n <= 7; ++n) eta.add(n, n, {{"unbalanced", 0.5 * std::pow(n, -1.0), 1e-2}});
  EXPECT_FALSE(eta.eta().has_value());
  EXPECT_EQ(eta.why_none(), "4 of 5 samples in this phase");
  eta.add(8, 8, {{"unbalanced", 0.5 / 8, 1e-2}});
  EXPECT_FALSE(eta.eta().has_value());  // the first forecast waits for a second
  EXPECT_EQ(eta.why_none(), "the first forecast of this phase, waiting for a second to confirm it");
  eta.add(9, 9, {{"unbalanced", 0.5 / 9, 1e-2}});
  EXPECT_TRUE(eta.eta().has_value()) << eta.why_none();
  EXPECT_NEAR(*eta.steps_left(), 50.0 - 9.0, 1e-9);  // 0.5 / n = 1e-2 at n = 50
  for (int n = 10; n <= 18; ++n) eta.add(n, n, {{"unbalanced", 0.1 + 0.01 * n, 1e-2}});  // rising again
  EXPECT_FALSE(eta.eta().has_value());
  EXPECT_EQ(eta.why_none(), "unbalanced not falling by 10 % over the last 10 samples");
}

TEST(ConvergenceEta, NoneWhileTheForecastEndMoves) {
  // 0.5 / n to n = 10 (end forecast at n = 50), then a flicker up to 0.075 at n = 11: the fit
  // over n = 6..11 has slope -0.455 and forecasts the end at n = 920, a move of 870 steps for
  // 909 left, above half of them: no estimate until two forecasts agree again.
  ConvergenceEta eta;
  for (int n = 1; n <= 10; ++n) eta.add(n, n, {{"unbalanced", 0.5 / n, 1e-2}});
  ASSERT_TRUE(eta.steps_left().has_value()) << eta.why_none();
  EXPECT_NEAR(*eta.steps_left(), 40.0, 1e-9);
  eta.add(11, 11, {{"unbalanced", 0.075, 1e-2}});
  EXPECT_FALSE(eta.steps_left().has_value());
  EXPECT_EQ(eta.why_none().rfind("the forecast end moved by ", 0), 0U) << eta.why_none();
}

TEST(ConvergenceEta, NoneForASaturatedMeasure) {
  // The pressure error of a gas-like packing: 0.999, 0.998, 0.997 ... would extrapolate to
  // days; it falls by far less than 10 % over the window, so no estimate is given.
  ConvergenceEta eta;
  for (int n = 1; n <= 10; ++n) eta.add(n, n, {{"p error", 0.999 - 0.001 * n, 1e-2}});
  EXPECT_FALSE(eta.eta().has_value());
  EXPECT_EQ(eta.why_none(), "p error not falling by 10 % over the last 6 samples");
}

TEST(ConvergenceEta, AllMetIsZeroAndDistancesArePrinted) {
  ConvergenceEta eta;
  for (int n = 1; n <= 10; ++n) eta.add(n, n, {{"p error", 1e-3, 1e-2}});
  ASSERT_TRUE(eta.eta().has_value());
  EXPECT_EQ(*eta.eta(), 0.0);
  const std::vector<Convergence> m = {{"p error", 0.031, 0.01}, {"Ek/Ee", 5e-4, 1e-3}};
  EXPECT_EQ(describe_distances(m), "p error 3.10e-02 > 1e-02 (3.1x), Ek/Ee 5.00e-04 < 1e-03 met");
}
