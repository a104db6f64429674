// The jager model (full Cattaneo-Mindlin under arbitrary histories) against closed forms.
// With u* = 3 mu N / (16 G* a) the full-slip displacement (Johnson 1985, eq. 7.38) and
// T(u) = mu N [1 - (1 - u/u*)^(3/2)] Mindlin's monotonic curve (eq. 7.39):
// - monotonic loading at constant N follows T(u) and slips at mu N; compliance 1/(8 G* a) at
//   the origin (1e-6, the curve's own curvature over the step);
// - unloading and reloading follow the Mindlin-Deresiewicz (Masing) branches
//   T = T_r - 2 T(|u_r - u| / 2) (Johnson eq. 7.42-7.43);
// - the energy lost per closed cycle of amplitude A is -4 A T_A + 8 int_0^A T(x) dx (the loop
//   area of those branches), to 1e-4 (trapezoid work over 4000 steps), and scales as A^3;
// - proportional loading dT/dN = c: no slip and T/N = c for |c| < mu, T = mu N above
//   (Mindlin & Deresiewicz 1953); N decreasing at fixed u follows T(u) of the current N
//   (the springs at the new edge slip);
// the 1-D cases are exact for straight step paths, so they hold to 1e-9 of mu N. Also: no
// energy is created on random closed paths (per step at worst -1e-7 mu N u*, the trapezoid's
// second-order term; in total the work put in equals dissipation plus stored energy to
// 1e-9), hertz_mindlin agrees on first loading up to
// T = 0.1 mu N within (u/u*)/4 + 1e-3, and the memory budget's error is measured.
#include "driver.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

using namespace graintrace::contact;
using namespace graintrace::contact::testing;

namespace {

constexpr double k_mu = 0.6;

struct Contact {
  Driver<JagerModel> d;
  double u = 0.0;  // tangential displacement along x so far, m
  explicit Contact(std::map<std::string, double, std::less<>> given = {}) : d(law("jager", given)) {}
  [[nodiscard]] double fn(double delta) const {
    return HertzMindlinModel::normal_force(HertzMindlinModel::prepare(law("hertz_mindlin")), delta, d.effective_radius());
  }
  /// Full-slip displacement u* = 3 mu N / (16 G* a) at overlap delta.
  [[nodiscard]] double u_star(double delta) const {
    const double a = std::sqrt(d.effective_radius() * delta);
    return 3.0 * k_mu * fn(delta) / (16.0 * d.c.effective_shear * a);
  }
  ModelOutput<double> go(double delta, double du) {
    u += du;
    return d.move(delta, du);
  }
};

double mindlin(double mu_n, double u, double u_star) {
  const double x = std::min(std::abs(u) / u_star, 1.0);
  return std::copysign(mu_n * (1.0 - std::pow(1.0 - x, 1.5)), u);
}

}  // namespace

TEST(Jager, MonotonicLoadingFollowsMindlinAndSlipsAtMuN1e9) {
  Contact c;
  const double delta = 4e-8;
  (void)c.go(delta, 0.0);
  const double delta_exact = c.d.previous_overlap;
  const double mu_n = k_mu * c.fn(delta_exact);
  const double us = c.u_star(delta_exact);
  EXPECT_NEAR(c.d.c.mu_kappa * delta_exact, us, 1e-12 * us);  // u* = mu kappa delta
  const int steps = 600;
  for (int k = 1; k <= steps; ++k) {
    const ModelOutput<double> out = c.go(delta, 1.2 * us / steps);
    ASSERT_NEAR(-out.force.x, mindlin(mu_n, c.u, us), 1e-9 * mu_n) << "u/u* = " << c.u / us;
    EXPECT_EQ(out.sliding, c.u > us * (1.0 + 1e-12));
  }
  Contact small;
  (void)small.go(delta, 0.0);
  const double du = us * 1e-6;
  const ModelOutput<double> first = small.go(delta, du);
  const double kt = 8.0 * small.d.c.effective_shear * std::sqrt(small.d.effective_radius() * delta_exact);
  EXPECT_NEAR(-first.force.x / du, kt, 1e-6 * kt);
}

TEST(Jager, UnloadingAndReloadingFollowMasingBranches1e9) {
  Contact c;
  const double delta = 4e-8;
  (void)c.go(delta, 0.0);
  const double mu_n = k_mu * c.fn(c.d.previous_overlap);
  const double us = c.u_star(c.d.previous_overlap);
  const double ur = 0.6 * us;
  const int steps = 300;
  for (int k = 0; k < steps; ++k) (void)c.go(delta, ur / steps);
  const double tr = mindlin(mu_n, ur, us);
  for (int k = 0; k < 2 * steps; ++k) {  // to -u_r
    const ModelOutput<double> out = c.go(delta, -ur / steps);
    ASSERT_NEAR(-out.force.x, tr - 2.0 * mindlin(mu_n, 0.5 * (ur - c.u), us), 1e-9 * mu_n);
  }
  for (int k = 0; k < 2 * steps; ++k) {  // back to +u_r: the loop closes
    const ModelOutput<double> out = c.go(delta, ur / steps);
    ASSERT_NEAR(-out.force.x, -tr + 2.0 * mindlin(mu_n, 0.5 * (c.u + ur), us), 1e-9 * mu_n);
  }
  EXPECT_NEAR(-c.d.history.tangential_force.x, tr, 1e-9 * mu_n);
}

namespace {
// Friction work of the second full cycle +-A (after the virgin quarter and a first cycle).
double cycle_loss(double amplitude_ratio, int steps_per_quarter, double* closed_form) {
  Contact c;
  const double delta = 4e-8;
  (void)c.go(delta, 0.0);
  const double mu_n = k_mu * c.fn(c.d.previous_overlap);
  const double us = c.u_star(c.d.previous_overlap);
  const double a = amplitude_ratio * us;
  const double du = a / steps_per_quarter;
  for (int k = 0; k < steps_per_quarter; ++k) (void)c.go(delta, du);
  double loss = 0.0;
  for (int cycle = 0; cycle < 2; ++cycle) {
    loss = 0.0;
    for (int k = 0; k < 2 * steps_per_quarter; ++k) loss += c.go(delta, -du).friction_work;
    for (int k = 0; k < 2 * steps_per_quarter; ++k) loss += c.go(delta, du).friction_work;
  }
  const double r = amplitude_ratio;
  const double ta = mu_n * (1.0 - std::pow(1.0 - r, 1.5));
  const double integral = mu_n * (a - 0.4 * us * (1.0 - std::pow(1.0 - r, 2.5)));
  *closed_form = -4.0 * a * ta + 8.0 * integral;
  return loss;
}
}  // namespace

TEST(Jager, CycleDissipationIsTheMasingLoopArea1e4AndScalesAsAmplitudeCubed) {
  for (double r : {0.3, 0.8}) {
    double expected = 0.0;
    const double loss = cycle_loss(r, 1000, &expected);
    EXPECT_NEAR(loss, expected, 1e-4 * expected) << "A/u* = " << r;
  }
  double e1 = 0.0, e2 = 0.0;
  const double small = cycle_loss(0.01, 400, &e1);
  const double twice = cycle_loss(0.02, 400, &e2);
  EXPECT_NEAR(small / twice, e1 / e2, 1e-3 * e1 / e2);
  EXPECT_NEAR(small / twice, 0.125, 0.01 * 0.125);  // A^3 (leading order: (1/8)(1 - O(A/u*)))
}

TEST(Jager, ProportionalLoadingBelowMuSticksAboveMuSlides1e6) {
  for (double ratio : {0.5, 2.0}) {  // dT/dN in units of mu
    Contact c;
    double delta = 1e-12;  // first touch (its springs entered with no tangential displacement: a (1e-12/4e-8)^1.5 effect)
    (void)c.go(delta, 0.0);
    const double kappa = c.d.c.mu_kappa / k_mu;
    double friction = 0.0;
    ModelOutput<double> out{};
    for (int k = 0; k < 400; ++k) {
      const double next = (k + 1) * 1e-10;
      out = c.go(next, ratio * k_mu * kappa * (next - delta));
      delta = next;
      friction += out.friction_work;
    }
    const double n = out.normal_force;
    if (ratio < 1.0) {
      // T/N = (du/d delta) / kappa = c, from the very first touch (no slip at all).
      EXPECT_NEAR(-out.force.x / n, ratio * k_mu, 1e-6 * k_mu);
      // Only the trapezoid's second-order term on the springs entering in a step (k |du|^2 / 12).
      EXPECT_NEAR(friction, 0.0, 1e-5 * n * c.u);
      EXPECT_FALSE(out.sliding);
    } else {
      EXPECT_NEAR(-out.force.x, k_mu * n, 1e-6 * k_mu * n);
      EXPECT_TRUE(out.sliding);
      EXPECT_GT(friction, 0.0);
    }
  }
}

TEST(Jager, DecreasingNormalForceAtFixedDisplacementFollowsMindlinOfCurrentN1e9) {
  Contact c;
  double delta = 5e-8;
  (void)c.go(delta, 0.0);
  const double u = 0.5 * c.u_star(c.d.previous_overlap);
  for (int k = 0; k < 200; ++k) (void)c.go(delta, u / 200);
  double friction = 0.0;
  while (delta > 2e-8) {
    delta -= 1e-10;
    const ModelOutput<double> out = c.go(delta, 0.0);
    friction += out.friction_work;
    const double now = c.d.previous_overlap;
    ASSERT_NEAR(-out.force.x, mindlin(k_mu * c.fn(now), c.u, c.u_star(now)), 1e-9 * k_mu * c.fn(now)) << delta;
  }
  EXPECT_GT(friction, 0.0);  // the springs at the receding edge slipped
}

TEST(Jager, AgreesWithIncrementalMindlinOnFirstLoadingBelowTenthOfMuN) {
  Contact c;
  Driver<HertzMindlinModel> hm(law("hertz_mindlin"));
  const double delta = 4e-8;
  (void)c.go(delta, 0.0);
  (void)hm.move(delta, 0.0);
  const double mu_n = k_mu * c.fn(c.d.previous_overlap);
  const double us = c.u_star(c.d.previous_overlap);
  for (int k = 0; k < 1000; ++k) {
    const ModelOutput<double> a = c.go(delta, 1e-4 * us);
    const ModelOutput<double> b = hm.move(delta, 1e-4 * us);
    if (-a.force.x > 0.1 * mu_n) break;
    const double tolerance = c.u / us / 4.0 + 1e-3;  // the Mindlin curve's own curvature
    ASSERT_NEAR(a.force.x / b.force.x, 1.0, tolerance) << "u/u* = " << c.u / us;
  }
}

namespace {
// A random path: normal loading with noise and tangential wandering in two directions.
struct PathStats {
  double min_step_friction = 0.0;
  double total_friction = 0.0;
  double input_work = 0.0;
  double final_energy = 0.0;
  double scale = 0.0;
  std::vector<double> force_x;
  double mean_legs = 0.0;
  double max_legs = 0.0;
};
PathStats random_path(std::map<std::string, double, std::less<>> given, bool closed, std::uint64_t seed) {
  Contact c(given);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  double delta = 3e-8;
  (void)c.go(delta, 0.0);
  const double us = c.u_star(delta);
  PathStats s;
  s.scale = k_mu * c.fn(delta) * us;
  std::vector<std::array<double, 3>> steps;
  Vec3 previous = Vec3::Zero();
  auto apply = [&](double dd, double dx, double dy) {
    delta += dd;
    const Vec3 du(dx, dy, 0.0);
    const double dt = 1e-9;
    const ModelOutput<double> out =
        c.d.step(Vec3(0, 0, 2 * k_radius - delta), du / dt, Vec3::Zero(), Vec3::Zero(), dt);
    const Vec3 f = to_vec3(out.tangential_force);
    s.input_work += -0.5 * (previous + f).dot(du);
    previous = f;
    s.min_step_friction = std::min(s.min_step_friction, out.friction_work);
    s.total_friction += out.friction_work;
    s.force_x.push_back(f.x());
    s.mean_legs += c.d.history.legs;
    s.max_legs = std::max(s.max_legs, c.d.history.legs);
  };
  for (int k = 0; k < 3000; ++k) {
    const double dd = 2e-12 + 1e-11 * g(rng);
    const double dx = 2e-3 * us * g(rng) + 2e-4 * us;
    const double dy = 2e-3 * us * g(rng);
    steps.push_back({dd, dx, dy});
    apply(dd, dx, dy);
  }
  if (closed) {  // retrace the path backwards to the start point
    for (auto it = steps.rbegin(); it != steps.rend(); ++it) apply(-(*it)[0], -(*it)[1], -(*it)[2]);
  }
  s.final_energy = c.d.history.tangential_energy;
  s.mean_legs /= static_cast<double>(s.force_x.size());
  return s;
}
}  // namespace

TEST(Jager, NoEnergyIsCreatedOnRandomClosedPaths) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const PathStats s = random_path({}, true, seed);
    // Per step, at worst the trapezoid's second-order term (steps of 2e-3 u*): >= -1e-7 mu N u*.
    EXPECT_GE(s.min_step_friction, -1e-7 * s.scale) << "seed " << seed;
    EXPECT_GT(s.total_friction, 0.0);
    EXPECT_GE(s.final_energy, 0.0);
    // Work put in = dissipated + stored (the stored energy starts at zero).
    EXPECT_NEAR(s.input_work, s.total_friction + s.final_energy, 1e-9 * s.scale);
    EXPECT_GT(s.input_work, 0.0);
  }
}

TEST(Jager, MemoryBudgetErrorIsMeasuredAndSmall) {
  const PathStats exact = random_path({{"jager_merge_tolerance", 0.0}}, false, 5);
  const PathStats standard = random_path({}, false, 5);
  const PathStats tight = random_path({{"jager_max_legs", 4.0}}, false, 5);
  double scale = 0.0, error_standard = 0.0, error_tight = 0.0;
  for (std::size_t k = 0; k < exact.force_x.size(); ++k) {
    scale = std::max(scale, std::abs(exact.force_x[k]));
    error_standard = std::max(error_standard, std::abs(standard.force_x[k] - exact.force_x[k]));
    error_tight = std::max(error_tight, std::abs(tight.force_x[k] - exact.force_x[k]));
  }
  std::printf("jager budget: legs mean %.2f max %.0f (tolerance 0, 12 legs); default: mean %.2f, max force error %.2e of max |T|; "
              "4 legs: %.2e\n",
              exact.mean_legs, exact.max_legs, standard.mean_legs, error_standard / scale, error_tight / scale);
  EXPECT_LT(error_standard, 1e-2 * scale);
  EXPECT_LT(error_tight, 1e-2 * scale);
}
