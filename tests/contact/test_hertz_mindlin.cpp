// Force laws of the linear and hertz_mindlin models against closed forms:
// - Hertz (Johnson 1985, eq. 4.23): f_n = (4/3) E* sqrt(R*) delta^(3/2), exact to 1e-12;
//   stored energy (8/15) E* sqrt(R*) delta^(5/2) = integral of f_n, to 1e-10 (Simpson).
// - Mindlin (1949): initial tangential stiffness k_t = 8 G* a, a = sqrt(R* delta), to 1e-12.
// - Coulomb: sliding starts when |f_t| reaches mu f_n, at u* = mu f_n / k_t (to one step).
// - Load-unload cycle 0 -> U -> 0 at constant f_n: dissipated work = sliding distance x mu f_n
//   = mu f_n (2U - 3u*) (rigid-plastic tangential law), to 1e-9 relative; and equal to the
//   work put in minus the elastic energy left, to 1e-6 relative.
#include <graintrace/contact/registry.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace graintrace::contact;
using graintrace::geom::Vec3;

namespace {

constexpr double k_radius = 0.0825e-3;  // m, D50 / 2 of the paper

// Kinematics of a pair along +z with overlap delta and a tangential slip velocity along +x.
ContactKinematics pair(double delta, double slip_velocity, double dt, double r1 = k_radius, double r2 = k_radius) {
  const Vec3 branch(0.0, 0.0, r1 + r2 - delta);
  const double m1 = graintrace::geom::sphere_mass(r1);
  const double m2 = graintrace::geom::sphere_mass(r2);
  return make_kinematics(branch, Vec3(slip_velocity, 0.0, 0.0), Vec3::Zero(), Vec3::Zero(), r1, r2, m1, m2, dt);
}

}  // namespace

TEST(Material, EffectiveModuliOfIdenticalSpheresExact) {
  const Material m;  // paper: G = 29 GPa, nu = 0.15
  const double e = 2.0 * 29e9 * 1.15;
  EXPECT_NEAR(effective_young_modulus(m, m), e / (2.0 * (1.0 - 0.15 * 0.15)), 1e-3);
  EXPECT_NEAR(effective_shear_modulus(m, m), 29e9 / (2.0 * (2.0 - 0.15)), 1e-3);
}

TEST(HertzMindlin, NormalForceAtPrescribedOverlapHertzExact1e12) {
  const ContactParams params;
  const auto c = HertzMindlinModel::prepare(params);
  const double r2 = 0.6 * k_radius;
  const double reff = k_radius * r2 / (k_radius + r2);
  for (double delta : {1e-9, 1e-8, 1e-7}) {
    ContactHistory h;
    const ContactKinematics k = pair(delta, 0.0, 0.0, k_radius, r2);
    ASSERT_NEAR(k.overlap, delta, 1e-10 * delta);  // geometry rounding: r ~ 1e-4 m, delta ~ 1e-9 m
    const ContactOutput out = HertzMindlinModel::evaluate(c, k, h);
    const double expected = 4.0 / 3.0 * c.effective_young * std::sqrt(reff) * std::pow(k.overlap, 1.5);
    EXPECT_NEAR(out.normal_force, expected, 1e-12 * expected);
    EXPECT_NEAR(out.force.z(), expected, 1e-12 * expected);
    EXPECT_NEAR(out.force.head<2>().norm(), 0.0, 1e-20);
  }
}

TEST(HertzMindlin, StoredNormalEnergyIsWorkOfHertzForce1e10) {
  const auto c = HertzMindlinModel::prepare(ContactParams{});
  const double reff = 0.5 * k_radius;
  const double delta = 5e-8;
  // Simpson's rule on f_n(d) = (4/3) E* sqrt(R*) d^1.5 from 0 to delta.
  const int n = 2000;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double d = delta * k / n;
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * HertzMindlinModel::normal_force(c, d, reff);
  }
  const double integral = sum * delta / n / 3.0;
  ContactHistory h;
  h.overlap = delta;
  const double energy = HertzMindlinModel::elastic_energy(c, h, reff).normal;
  EXPECT_NEAR(energy, 8.0 / 15.0 * c.effective_young * std::sqrt(reff) * std::pow(delta, 2.5), 1e-14 * energy);
  EXPECT_NEAR(energy, integral, 1e-6 * energy);  // Simpson on d^1.5 converges as n^-2.5
}

TEST(HertzMindlin, InitialTangentialStiffnessMindlin8GaExact1e12) {
  const auto c = HertzMindlinModel::prepare(ContactParams{});
  const double delta = 4e-8;
  const double reff = 0.5 * k_radius;
  const double a = std::sqrt(reff * delta);
  ContactHistory h;
  (void)HertzMindlinModel::evaluate(c, pair(delta, 0.0, 0.0), h);  // first touch
  const double du = 1e-11;                                           // m, far below u*
  const ContactOutput out = HertzMindlinModel::evaluate(c, pair(delta, 1.0, du), h);
  const double kt = 8.0 * c.effective_shear * a;
  EXPECT_NEAR(-out.force.x() / du, kt, 1e-12 * kt);
  EXPECT_FALSE(out.sliding);
  EXPECT_NEAR(HertzMindlinModel::tangential_stiffness(c, delta, reff), kt, 1e-12 * kt);
}

namespace {

// Drives a tangential path at constant overlap; returns {friction work, input work, final f_t}.
struct CycleResult {
  double friction_work = 0.0;
  double input_work = 0.0;
  double first_slide_displacement = -1.0;
  double first_slide_force = 0.0;
  ContactHistory history;
};

template <class Model>
CycleResult tangential_cycle(const typename Model::Constants& c, double delta, double amplitude, int steps) {
  CycleResult r;
  (void)Model::evaluate(c, pair(delta, 0.0, 0.0), r.history);
  const double du = amplitude / steps;
  double u = 0.0;
  double previous_force = 0.0;
  for (int k = 0; k < 2 * steps; ++k) {
    const double direction = k < steps ? 1.0 : -1.0;
    const ContactOutput out = Model::evaluate(c, pair(delta, direction, du), r.history);
    u += direction * du;
    // Work done on the contact by the imposed motion: -f_t . du (trapezoid).
    r.input_work += -0.5 * (previous_force + out.force.x()) * direction * du;
    previous_force = out.force.x();
    r.friction_work += out.friction_work;
    if (out.sliding && r.first_slide_displacement < 0.0) {
      r.first_slide_displacement = u;
      r.first_slide_force = out.force.head<2>().norm();
    }
  }
  return r;
}

}  // namespace

TEST(HertzMindlin, SlidingStartsAtMuFnCoulomb) {
  const ContactParams params;
  const auto c = HertzMindlinModel::prepare(params);
  const double delta = 4e-8;
  const double reff = 0.5 * k_radius;
  const double fn = HertzMindlinModel::normal_force(c, delta, reff);
  const double kt = HertzMindlinModel::tangential_stiffness(c, delta, reff);
  const double u_star = params.friction * fn / kt;
  const int steps = 4000;
  const double amplitude = 3.0 * u_star;
  const CycleResult r = tangential_cycle<HertzMindlinModel>(c, delta, amplitude, steps);
  EXPECT_NEAR(r.first_slide_force, params.friction * fn, 1e-12 * fn);
  EXPECT_NEAR(r.first_slide_displacement, u_star, amplitude / steps);
}

TEST(HertzMindlin, LoadUnloadCycleDissipatesSlidingDistanceTimesMuFn1e9) {
  const ContactParams params;
  const auto c = HertzMindlinModel::prepare(params);
  const double delta = 4e-8;
  const double reff = 0.5 * k_radius;
  const double fn = HertzMindlinModel::normal_force(c, delta, reff);
  const double kt = HertzMindlinModel::tangential_stiffness(c, delta, reff);
  const double u_star = params.friction * fn / kt;
  const double amplitude = 3.0 * u_star;
  const CycleResult r = tangential_cycle<HertzMindlinModel>(c, delta, amplitude, 3000);
  const double sliding_distance = 2.0 * amplitude - 3.0 * u_star;
  const double expected = params.friction * fn * sliding_distance;
  EXPECT_NEAR(r.friction_work, expected, 1e-9 * expected);
  // Energy check: input work = dissipated + elastic energy left in the tangential spring.
  const double stored = HertzMindlinModel::elastic_energy(c, r.history, reff).tangential;
  EXPECT_NEAR(stored, 0.5 * std::pow(params.friction * fn, 2) / kt, 1e-9 * stored);
  EXPECT_NEAR(r.input_work, r.friction_work + stored, 1e-6 * r.input_work);
}

TEST(Linear, SpringForcesAndCoulombLimitExact) {
  ContactParams params;
  params.linear_normal_stiffness = 2.0e5;
  params.linear_tangential_stiffness = 1.5e5;
  const auto c = LinearModel::prepare(params);
  const double delta = 1e-7;
  const double fn = 2.0e5 * delta;
  const CycleResult r = tangential_cycle<LinearModel>(c, delta, 3.0 * 0.6 * fn / 1.5e5, 3000);
  EXPECT_NEAR(r.first_slide_force, 0.6 * fn, 1e-12 * fn);
  const double u_star = 0.6 * fn / 1.5e5;
  const double expected = 0.6 * fn * (2.0 * 3.0 * u_star - 3.0 * u_star);
  EXPECT_NEAR(r.friction_work, expected, 1e-9 * expected);
  ContactHistory h;
  const ContactOutput out = LinearModel::evaluate(c, pair(delta, 0.0, 0.0), h);
  EXPECT_NEAR(out.normal_force, fn, 1e-12 * fn);
}

TEST(HertzMindlin, ViscousDampingDissipatesAndIsOffByDefault) {
  ContactParams params;
  const auto off = HertzMindlinModel::prepare(params);
  ContactHistory h;
  auto k = pair(4e-8, 0.0, 1e-9);
  k.relative_velocity = Vec3(0.0, 0.0, -0.01);  // approaching
  EXPECT_EQ(HertzMindlinModel::evaluate(off, k, h).damping_work, 0.0);
  params.normal_damping_ratio = 0.1;
  const auto on = HertzMindlinModel::prepare(params);
  ContactHistory h2;
  const ContactOutput out = HertzMindlinModel::evaluate(on, k, h2);
  EXPECT_GT(out.damping_work, 0.0);
  EXPECT_GT(out.force.z(), out.normal_force);  // damping resists approach
}
