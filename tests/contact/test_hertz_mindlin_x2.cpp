// The 2-lane hertz_mindlin routine (hertz_mindlin_x2.hpp) against the scalar one it mirrors:
// for random pairs covering first touch, loading, unloading, sticking and Coulomb sliding,
// large and tiny rotations of the contact plane (both sides of the series / division switches)
// each lane's force, normal force, stiffness, friction work, sliding flag and updated history
// have exactly the bits of make_pair_kinematics + HertzMindlinModel::evaluate. Source: the
// header's claim that the kernel's two paths are interchangeable bit for bit.
#include <graintrace/contact/hertz_mindlin_x2.hpp>
#include <graintrace/contact/registry.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <random>

using namespace graintrace::contact;
using graintrace::geom::Vec3;

#if GRAINTRACE_HAVE_X2
namespace {

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0; }

struct Case {
  Vec3 branch, centre_velocity, omega_first, omega_second;
  double radius_first, radius_second;
  ContactHistory history;
};

Case random_case(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double s) { return Vec3(u(rng) * s, u(rng) * s, u(rng) * s); };
  Case c;
  c.radius_first = 0.08e-3 * (1.0 + 0.2 * u(rng));
  c.radius_second = 0.08e-3 * (1.0 + 0.2 * u(rng));
  const double overlap = 1e-7 * (1.5 + u(rng));
  const Vec3 n = vec(1.0).normalized();
  c.branch = (c.radius_first + c.radius_second - overlap) * n;
  c.centre_velocity = vec(kind == 3 ? 1.0 : 1e-3);
  const double spin = kind == 2 ? 1e6 : 10.0;  // kind 2: large twirl (division branch)
  c.omega_first = vec(spin);
  c.omega_second = vec(spin);
  Vec3 n0 = kind == 2 ? Vec3((n + vec(0.3)).normalized()) : Vec3((n + vec(1e-6)).normalized());
  Vec3 t = vec(kind == 4 ? 10.0 : 1e-3);  // kind 4: far beyond the Coulomb cap (sliding)
  t -= t.dot(n0) * n0;
  c.history.normal = n0;
  c.history.tangential_force = t;
  c.history.overlap = kind == 0 ? 0.0 : overlap * (1.0 + 0.01 * u(rng));  // kind 0: first touch
  return c;
}

}  // namespace

TEST(HertzMindlinX2, LanesMatchTheScalarRoutineBitForBit) {
  ContactParams params;
  const HertzMindlinModel::Constants constants = HertzMindlinModel::prepare(params);
  const double dt = 2e-8;
  std::mt19937_64 rng(42);
  int sliding = 0;
  int unloading = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Case c[2] = {random_case(rng, trial % 5), random_case(rng, (trial / 5) % 5)};
    namespace x2 = graintrace::contact::x2;
    x2::PairInput in;
    in.branch = x2::load(c[0].branch, c[1].branch);
    in.distance = x2::sqrt2(x2::v2d{c[0].branch.squaredNorm(), c[1].branch.squaredNorm()});
    in.centre_velocity = x2::load(c[0].centre_velocity, c[1].centre_velocity);
    in.omega_first = x2::load(c[0].omega_first, c[1].omega_first);
    in.omega_second = x2::load(c[0].omega_second, c[1].omega_second);
    in.radius_first = x2::v2d{c[0].radius_first, c[1].radius_first};
    in.radius_second = x2::v2d{c[0].radius_second, c[1].radius_second};
    double reff[2];
    for (int k = 0; k < 2; ++k) reff[k] = c[k].radius_first * c[k].radius_second / (c[k].radius_first + c[k].radius_second);
    in.effective_radius = x2::v2d{reff[0], reff[1]};
    in.tangential_force = x2::load(c[0].history.tangential_force, c[1].history.tangential_force);
    in.previous_normal = x2::load(c[0].history.normal, c[1].history.normal);
    in.previous_overlap = x2::v2d{c[0].history.overlap, c[1].history.overlap};
    const x2::PairResult r = x2::hertz_mindlin(constants, in, dt);
    for (int k = 0; k < 2; ++k) {
      ContactHistory h = c[k].history;
      const ContactKinematics kin = make_pair_kinematics(c[k].branch, in.distance[k], c[k].centre_velocity,
                                                         c[k].omega_first, c[k].omega_second, c[k].radius_first,
                                                         c[k].radius_second, reff[k], 1e-9, dt);
      unloading += c[k].history.overlap > 0.0 && kin.overlap < c[k].history.overlap;
      const ContactOutput out = HertzMindlinModel::evaluate(constants, kin, h);
      sliding += out.sliding;
      ASSERT_TRUE(same(out.force, x2::lane(r.force, k))) << "trial " << trial << " lane " << k;
      ASSERT_TRUE(same(out.normal_force, r.normal_force[k]));
      ASSERT_TRUE(same(out.normal_stiffness, r.normal_stiffness[k]));
      ASSERT_TRUE(same(out.friction_work, r.friction_work[k]));
      ASSERT_EQ(out.sliding, r.sliding[k] != 0);
      ASSERT_TRUE(same(h.tangential_force, x2::lane(r.tangential_force, k))) << "trial " << trial << " lane " << k;
      ASSERT_TRUE(same(h.normal, x2::lane(r.normal, k)));
      ASSERT_TRUE(same(h.overlap, r.overlap[k]));
    }
  }
  EXPECT_GT(sliding, 500);
  EXPECT_GT(unloading, 500);
}
#endif
