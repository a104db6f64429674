// Force laws of the linear and hertz_mindlin models against closed forms:
// - Hertz (Johnson 1985, eq. 4.23): f_n = (4/3) E* sqrt(R*) delta^(3/2), exact to 1e-12;
//   stored energy (8/15) E* sqrt(R*) delta^(5/2) = integral of f_n (Simpson, 1e-6).
// - Mindlin (1949): initial tangential stiffness k_t = 8 G* a, a = sqrt(R* delta), to 1e-12.
// - Coulomb: sliding starts when |f_t| reaches mu f_n, at u* = mu f_n / k_t (to one step).
// - Load-unload cycle 0 -> U -> 0 at constant f_n: dissipated work = sliding distance x mu f_n
//   = mu f_n (2U - 3u*) (rigid-plastic tangential law) to 1e-9 relative, and the work put in
//   (trapezoid, as the kernel's integrator) = friction + stored energy to 1e-12 relative.
// - Rescale work: loading then unloading the normal overlap under a tangential force books
//   exactly the drop of |f_t|^2 / (2 k_t) (1e-12).
#include "driver.hpp"

#include <gtest/gtest.h>

using namespace graintrace::contact;
using namespace graintrace::contact::testing;

TEST(Law, EffectiveModuliOfIdenticalSpheresExact) {
  const double e = 2.0 * 29e9 * 1.15;
  EXPECT_NEAR(effective_young_modulus(29e9, 0.15), e / (2.0 * (1.0 - 0.15 * 0.15)), 1e-3);
  EXPECT_NEAR(effective_shear_modulus(29e9, 0.15), 29e9 / (2.0 * (2.0 - 0.15)), 1e-3);
}

TEST(HertzMindlin, NormalForceAtPrescribedOverlapHertzExact1e12) {
  for (double delta : {1e-9, 1e-8, 1e-7}) {
    Driver<HertzMindlinModel> d(law("hertz_mindlin"));
    d.r2 = 0.6 * k_radius;
    const ModelOutput<double> out = d.move(delta, 0.0);
    ASSERT_NEAR(d.previous_overlap, delta, 1e-10 * delta);  // geometry rounding: r ~ 1e-4 m, delta ~ 1e-9 m
    const double expected =
        4.0 / 3.0 * d.c.effective_young * std::sqrt(d.effective_radius()) * std::pow(d.previous_overlap, 1.5);
    EXPECT_NEAR(out.normal_force, expected, 1e-12 * expected);
    EXPECT_NEAR(out.force.z, expected, 1e-12 * expected);
    EXPECT_NEAR(std::hypot(out.force.x, out.force.y), 0.0, 1e-20);
  }
}

TEST(HertzMindlin, StoredNormalEnergyIsWorkOfHertzForce1e6) {
  const auto c = HertzMindlinModel::prepare(law("hertz_mindlin"));
  const double reff = 0.5 * k_radius;
  const double delta = 5e-8;
  const int n = 2000;  // Simpson's rule on f_n(d) from 0 to delta
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * HertzMindlinModel::normal_force(c, delta * k / n, reff);
  }
  const double integral = sum * delta / n / 3.0;
  const HertzMindlinModel::History<double> h{};
  const double energy = HertzMindlinModel::elastic_energy(c, h, delta, reff).normal;
  EXPECT_NEAR(energy, 8.0 / 15.0 * c.effective_young * std::sqrt(reff) * std::pow(delta, 2.5), 1e-14 * energy);
  EXPECT_NEAR(energy, integral, 1e-6 * energy);  // Simpson on d^1.5 converges as n^-2.5
}

TEST(HertzMindlin, InitialTangentialStiffnessMindlin8GaExact1e12) {
  Driver<HertzMindlinModel> d(law("hertz_mindlin"));
  const double delta = 4e-8;
  (void)d.move(delta, 0.0);  // first touch
  const double du = 1e-11;   // m, far below u*
  const ModelOutput<double> out = d.move(delta, du);
  const double kt = 8.0 * d.c.effective_shear * std::sqrt(d.effective_radius() * d.previous_overlap);
  EXPECT_NEAR(-out.force.x / du, kt, 1e-12 * kt);
  EXPECT_FALSE(out.sliding);
  EXPECT_NEAR(HertzMindlinModel::tangential_stiffness(d.c, d.previous_overlap, d.effective_radius()), kt, 1e-12 * kt);
}

namespace {

// Drives 0 -> U -> 0 at constant overlap; friction work, input work (trapezoid) and the first slide.
template <class Model>
struct Cycle {
  double friction_work = 0.0;
  double input_work = 0.0;
  double first_slide_displacement = -1.0;
  double first_slide_force = 0.0;
  double stored = 0.0;
};

template <class Model>
Cycle<Model> tangential_cycle(Driver<Model>& d, double delta, double amplitude, int steps) {
  Cycle<Model> r;
  (void)d.move(delta, 0.0);
  const double du = amplitude / steps;
  double u = 0.0;
  double previous_force = 0.0;
  for (int k = 0; k < 2 * steps; ++k) {
    const double direction = k < steps ? 1.0 : -1.0;
    const ModelOutput<double> out = d.move(delta, direction * du);
    u += direction * du;
    r.input_work += -0.5 * (previous_force + out.force.x) * direction * du;
    previous_force = out.force.x;
    r.friction_work += out.friction_work;
    if (out.sliding && r.first_slide_displacement < 0.0) {
      r.first_slide_displacement = u;
      r.first_slide_force = std::hypot(out.force.x, out.force.y);
    }
  }
  r.stored = Model::elastic_energy(d.c, d.history, d.previous_overlap, d.effective_radius()).tangential;
  return r;
}

}  // namespace

TEST(HertzMindlin, SlidingStartsAtMuFnCoulomb) {
  Driver<HertzMindlinModel> d(law("hertz_mindlin"));
  const double delta = 4e-8;
  const double fn = HertzMindlinModel::normal_force(d.c, delta, d.effective_radius());
  const double kt = HertzMindlinModel::tangential_stiffness(d.c, delta, d.effective_radius());
  const double u_star = 0.6 * fn / kt;
  const int steps = 4000;
  const auto r = tangential_cycle(d, delta, 3.0 * u_star, steps);
  EXPECT_NEAR(r.first_slide_force, 0.6 * fn, 1e-9 * fn);
  EXPECT_NEAR(r.first_slide_displacement, u_star, 3.0 * u_star / steps);
}

TEST(HertzMindlin, LoadUnloadCycleDissipatesSlidingDistanceTimesMuFn1e9) {
  Driver<HertzMindlinModel> d(law("hertz_mindlin"));
  const double delta = 4e-8;
  const auto r0 = tangential_cycle(d, delta, 0.0, 1);  // geometry of the pair: the exact overlap
  const double fn = HertzMindlinModel::normal_force(d.c, d.previous_overlap, d.effective_radius());
  const double kt = HertzMindlinModel::tangential_stiffness(d.c, d.previous_overlap, d.effective_radius());
  const double u_star = 0.6 * fn / kt;
  const double amplitude = 3.0 * u_star;
  Driver<HertzMindlinModel> e(law("hertz_mindlin"));
  const auto r = tangential_cycle(e, delta, amplitude, 3000);
  const double expected = 0.6 * fn * (2.0 * amplitude - 3.0 * u_star);
  EXPECT_NEAR(r.friction_work, expected, 1e-9 * expected);
  EXPECT_NEAR(r.stored, 0.5 * std::pow(0.6 * fn, 2) / kt, 1e-9 * r.stored);
  EXPECT_NEAR(r.input_work, r.friction_work + r.stored, 1e-12 * r.input_work);
  (void)r0;
}

TEST(HertzMindlin, RescaleWorkIsTheDropOfStoredTangentialEnergy1e12) {
  Driver<HertzMindlinModel> d(law("hertz_mindlin"));
  const double delta = 4e-8;
  (void)d.move(delta, 0.0);
  (void)d.move(delta, 2e-10);  // below u*
  auto stored = [&] {
    return HertzMindlinModel::elastic_energy(d.c, d.history, d.previous_overlap, d.effective_radius()).tangential;
  };
  for (double next : {5e-8, 3e-8}) {  // load, then unload, at fixed tangential position
    const double before = stored();
    const ModelOutput<double> out = d.move(next, 0.0);
    EXPECT_GT(out.rescale_work, 0.0);
    EXPECT_NEAR(out.rescale_work, before - stored(), 1e-12 * before);
  }
}

TEST(Linear, SpringForcesAndCoulombLimitExact) {
  Driver<LinearModel> d(law("linear", {{"linear_normal_stiffness", 2.0e5}, {"linear_tangential_stiffness", 1.5e5}}));
  const double delta = 1e-7;
  const double fn0 = 2.0e5 * delta;
  const auto r = tangential_cycle(d, delta, 3.0 * 0.6 * fn0 / 1.5e5, 3000);
  const double fn = 2.0e5 * d.previous_overlap;
  EXPECT_NEAR(r.first_slide_force, 0.6 * fn, 1e-9 * fn);
  const double u_star = 0.6 * fn / 1.5e5;
  const double amplitude = 3.0 * 0.6 * fn0 / 1.5e5;
  const double expected = 0.6 * fn * (2.0 * amplitude - 3.0 * u_star);
  EXPECT_NEAR(r.friction_work, expected, 1e-9 * expected);
  EXPECT_NEAR(r.input_work, r.friction_work + r.stored, 1e-12 * r.input_work);
}

TEST(ViscousDamping, DissipatesOnlyWhenOnAndNeverTensile) {
  auto damped = [](double ratio, double only_sticking, double approach) {
    Driver<HertzMindlinModel> d(law("hertz_mindlin", {{"normal_damping_ratio", ratio}, {"damping_only_sticking", only_sticking}}));
    const auto damping =
        ViscousDamping::prepare(law("hertz_mindlin", {{"normal_damping_ratio", ratio}, {"damping_only_sticking", only_sticking}}));
    const double r = k_radius;
    const PairKinematics<double> k =
        make_kinematics(Vec3(0, 0, 2 * r - 4e-8), Vec3(0, 0, -approach), Vec3::Zero(), Vec3::Zero(), r, r,
                        graintrace::geom::sphere_mass(r), graintrace::geom::sphere_mass(r), 1e-9, Vec3(0, 0, 1), 4e-8);
    ModelOutput<double> out = HertzMindlinModel::evaluate(d.c, k, d.history);
    const double elastic = out.force.z;
    const double work = ViscousDamping::apply(damping, k, out);
    return std::array<double, 3>{work, out.force.z, elastic};
  };
  EXPECT_EQ(damped(0.0, 1.0, 0.01)[0], 0.0);
  const auto on = damped(0.1, 1.0, 0.01);
  EXPECT_GT(on[0], 0.0);
  EXPECT_GT(on[1], on[2]);                        // resists approach
  EXPECT_GE(damped(0.1, 1.0, -1e3)[1], 0.0);      // fast separation: never tensile
}
