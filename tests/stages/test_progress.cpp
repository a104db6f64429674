// The convergence ETA of gt-compact's progress line (issue 14 §4): extrapolated from the
// measures themselves (a power-law decay in the steps since the phase began), never a
// fraction of max_steps; none while a measure is not decreasing. The expected values are the
// closed-form crossing of each synthetic decay with its tolerance.
#include <graintrace/core/error.hpp>
#include <graintrace/stages/run_loop.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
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

using graintrace::stages::FrictionStage;
using graintrace::stages::friction_search_outlook;

// The friction search's forecast (run_loop.hpp), on the paper scene's seed-1 numbers
// (6400 spheres, target e 0.576 +- 0.003; settled 0.5977 at mu 0.6 after 294 000 steps, 0.5904
// at 0.48 after 112 000): the expected values are the rule's arithmetic, worked by hand.
TEST(FrictionSearchOutlook, NoForecastUntilALoweringHasResponded) {
  // The law's friction still settling: no stage forecast (whether a lowering is needed is unknown).
  auto o = friction_search_outlook({}, false, 0, 0.62, 0.576, 0.003, 50000, 10000);
  EXPECT_FALSE(o.steps_after.has_value());
  EXPECT_EQ(o.earliest_end, 10000);
  // A lowering at step 294 000, 4000 steps in: within its response time.
  o = friction_search_outlook({{0.5977, 294000}}, false, 294000, 0.596, 0.576, 0.003, 298000, 10000);
  EXPECT_FALSE(o.steps_after.has_value());
  EXPECT_EQ(o.earliest_end, 304000);
  // Once the target is reached, the re-equilibration in progress is all that is left.
  o = friction_search_outlook({{0.5977, 294000}}, true, 508100, 0.576, 0.576, 0.003, 520000, 10000);
  ASSERT_TRUE(o.steps_after.has_value());
  EXPECT_EQ(*o.steps_after, 0.0);
}

TEST(FrictionSearchOutlook, FirstLoweringCountsStagesLikeItself) {
  // 20 000 steps into the first lowering at e 0.5880: drop 0.0097 so far, still 0.0090 above
  // 0.579: round(0.928) = 1 more stage as long as this one, then the response time.
  const auto o = friction_search_outlook({{0.5977, 294000}}, false, 294000, 0.5880, 0.576, 0.003, 314000, 10000);
  ASSERT_TRUE(o.steps_after.has_value());
  EXPECT_EQ(*o.steps_after, 10000.0);
  EXPECT_EQ(o.like_this_phase, 1.0);
}

TEST(FrictionSearchOutlook, LaterLoweringsTakeTheMeanCompletedStage) {
  // In the second lowering at e 0.5880 (drop 0.0024 so far; the last completed one 0.0073 is
  // larger): this stage should end near 0.5904 - 0.0073 = 0.5831, 0.0041 above 0.579:
  // round(0.56) = 1 more stage of 112 000 steps, plus 10 000.
  auto o = friction_search_outlook({{0.5977, 294000}, {0.5904, 112000}}, false, 406000, 0.5880, 0.576, 0.003,
                                   420000, 10000);
  ASSERT_TRUE(o.steps_after.has_value());
  EXPECT_NEAR(*o.steps_after, 122000.0, 1e-9);
  EXPECT_EQ(o.like_this_phase, 0.0);
  // Once it has collapsed to 0.5815 (drop 0.0089): 0.0025 above, round(0.28) = 0: only the
  // re-equilibration follows.
  o = friction_search_outlook({{0.5977, 294000}, {0.5904, 112000}}, false, 406000, 0.5815, 0.576, 0.003, 430000,
                              10000);
  EXPECT_NEAR(*o.steps_after, 10000.0, 1e-9);
  // A lowering that has not densified the packing at all gives no forecast.
  o = friction_search_outlook({{0.5977, 294000}}, false, 294000, 0.5980, 0.576, 0.003, 314000, 10000);
  EXPECT_FALSE(o.steps_after.has_value());
}

TEST(FrictionSearchOutlook, StageStepsAddPhasesLikeThisOne) {
  // A phase restarted at 50 000 decaying as 0.05 ((n - 50000)/1000)^-1 to 1e-3: it ends at
  // n - 50000 = 5e4 (test ThePhaseStartsAtRestart...); sampled to 70 000, 30 000 steps left.
  ConvergenceEta eta;
  eta.restart(50000);
  for (std::int64_t n = 52000; n <= 70000; n += 2000)
    eta.add(n, 1e-3 * static_cast<double>(n), {{"Ek/Ee", power_law(0.05, 1.0, n - 50000), 1e-3}});
  graintrace::stages::Outlook o;
  o.steps_after = 10000.0;
  o.like_this_phase = 2.0;
  ASSERT_TRUE(graintrace::stages::phase_steps_left(eta, o, 70000).has_value()) << eta.why_none();
  EXPECT_NEAR(*graintrace::stages::phase_steps_left(eta, o, 70000), 30000.0, 1e-6 * 3e4);
  // 30 000 left + 10 000 + 2 phases of 50 000.
  EXPECT_NEAR(*graintrace::stages::stage_steps_left(eta, o, 70000), 140000.0, 1e-6 * 1.4e5);
  o.earliest_end = 120000;  // the phase cannot end before: 50 000 left, phases of 70 000
  EXPECT_NEAR(*graintrace::stages::stage_steps_left(eta, o, 70000), 50000.0 + 10000.0 + 140000.0, 1e-6 * 2e5);
  o.steps_after = std::nullopt;
  EXPECT_FALSE(graintrace::stages::stage_steps_left(eta, o, 70000).has_value());
}

// gt-compact's stage forecast (run_loop.hpp settling_void_ratio). Source: a geometric decay
// e_n = e_inf + A r^n is fitted exactly by Aitken's delta-squared on any three equally spaced
// terms, so on such a sequence the limit comes back to rounding (tolerance 1e-12).
TEST(SettlingVoidRatio, RecoversTheLimitOfAGeometricDecay) {
  using graintrace::stages::settling_void_ratio;
  for (const double r : {0.3, 0.8, 0.97}) {
    std::vector<double> e;
    for (int n = 0; n <= 10; ++n) e.push_back(0.5861 + 0.0127 * std::pow(r, n));
    EXPECT_NEAR(settling_void_ratio(e), 0.5861, 1e-12) << "ratio per check " << r;
  }
  // A fall that has stopped heads for its last value; one that is not slowing, for none yet.
  EXPECT_EQ(settling_void_ratio({0.59, 0.589, 0.589}), 0.589);
  EXPECT_EQ(settling_void_ratio({0.59, 0.589, 0.5895}), 0.5895);
  EXPECT_EQ(settling_void_ratio({0.59, 0.589, 0.588}), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(settling_void_ratio({0.59, 0.5895, 0.588}), -std::numeric_limits<double>::infinity());
  EXPECT_THROW((void)settling_void_ratio({0.59, 0.589}), graintrace::Error);
}
