// One evaluate for every number width: the hertz_mindlin and linear models (with viscous
// damping) run in two lanes (SSE2) give exactly the bits of the scalar path, over random
// contacts covering first touch, loading, unloading, sliding and large turns of the contact
// plane. Source: IEEE-754 correctly rounded + - * / sqrt, no fused multiply-add (core/simd.hpp).
#include "driver.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace graintrace::contact;
using namespace graintrace::contact::testing;

#if GRAINTRACE_SIMD_SSE2
namespace {

using graintrace::simd::f64x2;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Model>
void check_lanes(const ContactLaw& contact_law) {
  const auto c = Model::prepare(contact_law);
  const auto damping = ViscousDamping::prepare(contact_law);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int sliding = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    PairKinematics<double> k[2];
    typename Model::template History<double> h[2];
    for (auto& kk : k) {
      const Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized();
      const Vec3 n0 = trial % 3 == 0 ? Vec3(n + 0.3 * Vec3(u(rng), u(rng), u(rng))).normalized() : n;
      kk.normal = to_v3(n);
      kk.overlap = 4e-8 * (1.0 + 0.5 * u(rng));
      kk.relative_velocity = to_v3(Vec3(u(rng), u(rng), u(rng)) * (trial % 5 == 0 ? 10.0 : 0.01));
      kk.twirl_angle = 1e-3 * u(rng);
      kk.effective_radius = 0.5 * k_radius;
      kk.effective_mass = 1e-8;
      kk.previous_normal = to_v3(n0);
      kk.previous_overlap = trial % 7 == 0 ? 0.0 : kk.overlap * (1.0 + 0.01 * u(rng));
      kk.time_step = 1e-8;
    }
    for (auto& hh : h) hh.tangential_force = to_v3(Vec3(u(rng), u(rng), u(rng)) * 1e-3);
    // Two lanes.
    PairKinematics<f64x2> kv;
    auto pack = [](double a, double b) { return f64x2{a, b}; };
    auto pack3 = [&](const V3<double>& a, const V3<double>& b) { return V3<f64x2>{pack(a.x, b.x), pack(a.y, b.y), pack(a.z, b.z)}; };
    kv.normal = pack3(k[0].normal, k[1].normal);
    kv.overlap = pack(k[0].overlap, k[1].overlap);
    kv.relative_velocity = pack3(k[0].relative_velocity, k[1].relative_velocity);
    kv.twirl_angle = pack(k[0].twirl_angle, k[1].twirl_angle);
    kv.effective_radius = pack(k[0].effective_radius, k[1].effective_radius);
    kv.effective_mass = pack(k[0].effective_mass, k[1].effective_mass);
    kv.previous_normal = pack3(k[0].previous_normal, k[1].previous_normal);
    kv.previous_overlap = pack(k[0].previous_overlap, k[1].previous_overlap);
    kv.time_step = 1e-8;
    typename Model::template History<f64x2> hv;
    hv.tangential_force = pack3(h[0].tangential_force, h[1].tangential_force);
    ModelOutput<f64x2> ov = Model::evaluate(c, kv, hv);
    const f64x2 wv = ViscousDamping::apply(damping, kv, ov);
    for (int q = 0; q < 2; ++q) {
      ModelOutput<double> o = Model::evaluate(c, k[q], h[q]);
      const double w = ViscousDamping::apply(damping, k[q], o);
      sliding += o.sliding ? 1 : 0;
      EXPECT_TRUE(same_bits(o.force.x, ov.force.x[q]) && same_bits(o.force.y, ov.force.y[q]) &&
                  same_bits(o.force.z, ov.force.z[q]));
      EXPECT_TRUE(same_bits(h[q].tangential_force.x, hv.tangential_force.x[q]) &&
                  same_bits(h[q].tangential_force.z, hv.tangential_force.z[q]));
      EXPECT_TRUE(same_bits(o.friction_work, ov.friction_work[q]));
      EXPECT_TRUE(same_bits(o.rescale_work, ov.rescale_work[q]));
      EXPECT_TRUE(same_bits(w, wv[q]));
      EXPECT_EQ(o.sliding, ov.sliding[q] != 0);
    }
  }
  EXPECT_GT(sliding, 100);  // the sliding branch was exercised
}

}  // namespace

TEST(Lanes, HertzMindlinTwoLanesHaveScalarBits) {
  check_lanes<HertzMindlinModel>(law("hertz_mindlin", {{"normal_damping_ratio", 0.05}, {"tangential_damping_ratio", 0.05}}));
}
TEST(Lanes, LinearTwoLanesHaveScalarBits) {
  check_lanes<LinearModel>(law("linear", {{"normal_damping_ratio", 0.05}, {"damping_only_sticking", 0.0}}));
}
#else
TEST(Lanes, HertzMindlinTwoLanesHaveScalarBits) { GTEST_SKIP() << "no SSE2 on this target: only the scalar width exists"; }
#endif
