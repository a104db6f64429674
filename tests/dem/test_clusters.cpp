// Scenes of rigid sphere clusters: contacts between member spheres of different particles,
// through the same force kernel and contact models as spheres. Sources and tolerances:
// - two octahedral clusters colliding obliquely, spinning, frictionless Hertz (elastic): linear
//   and angular momentum are conserved by Newton's third law and the contact torques' lever arms
//   (each contact's forces act at one point), so to rounding (1e-12 of m v d); kinetic + elastic
//   energy within 0.1 % of its initial value after the clusters separate (velocity Verlet);
// - the same with friction (Jäger and incremental Mindlin): momenta still to rounding;
// - no contact joins two members of one particle;
// - the kernel's stress sum with member branches corrected to body-centre branches equals the
//   direct sum over contacts of (x_q - x_p) (x) f (DESIGN.md §3), to 1e-12 relative;
// - 1 and 2 threads give the same bits, and so does a count changing between steps; a run
//   captured, restored into a fresh Simulation and continued gives the same bits as the uninterrupted run (DESIGN.md §4, §6);
// - a sphere-only scene never enters the cluster path (Simulation::clusters() false).
#include "support.hpp"

#include <graintrace/core/rng.hpp>
#include <graintrace/dem/checkpoint.hpp>
#include <graintrace/dem/rigid_body.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

namespace {

constexpr double k_size = 0.0825e-3;  ///< nominal radius, m

struct Momenta {
  Vec3 linear = Vec3::Zero();
  Vec3 angular = Vec3::Zero();
  double energy = 0.0;  ///< kinetic + elastic, J
};

/// Momenta about the point `about` (the pair's start, near the cell's corner: small coordinates
/// keep the positions' own rounding small).
Momenta momenta(const System& s, const Vec3& about) {
  Momenta m;
  const Particles& p = s.particles;
  for (std::size_t b = 0; b < p.size(); ++b) {
    m.linear += p.mass[b] * p.velocity[b];
    const geom::BodyShape& body = s.shapes.body(p.species[b]);
    const Vec3 moments = body.principal_moments * (p.mass[b] / body.volume * p.radius[b] * p.radius[b]);
    m.angular += (p.position[b] - about).cross(p.mass[b] * p.velocity[b]) +
                 rigid::angular_momentum(p.orientation[b], moments, p.angular_velocity[b]);
  }
  const Diagnostics d = compute_diagnostics(s);
  m.energy = d.translational_kinetic_energy + d.rotational_kinetic_energy + d.normal_elastic_energy +
             d.tangential_elastic_energy;
  return m;
}

const Vec3 k_about = Vec3::Constant(4.0 * k_size);

/// Two octahedral clusters approaching along x, the second turned by about 45 degrees about z so
/// that the first one's +x satellite strikes between two of its satellites (two member contacts
/// at once), slightly off-centre, tilted and spinning.
System colliding_pair(const std::string& model, double friction) {
  System s;
  const double side = 30.0 * k_size;
  s.cell = geom::PeriodicCell::box(side, side, side);
  s.set_law(graintrace::contact::make_law(model, {{"friction", friction}}, "test"));
  const std::int32_t cluster = s.shapes.add(geom::octahedral_cluster());
  s.add_particle(0, cluster, k_size, k_about, Quat(Eigen::AngleAxisd(0.02, Vec3(1, 1, 0).normalized())));
  s.add_particle(1, cluster, k_size, k_about + Vec3(2.24 * k_size, 2e-4 * k_size, 1e-4 * k_size),
                 Quat(Eigen::AngleAxisd(std::numbers::pi / 4 + 1e-4, Vec3(0.001, 0.002, 1).normalized())));
  s.particles.velocity[0] = Vec3(0.2, 0.0, 0.01);
  s.particles.velocity[1] = Vec3(-0.2, 0.02, 0.0);
  s.particles.angular_velocity[0] = Vec3(0.0, 30.0, -50.0);
  s.particles.angular_velocity[1] = Vec3(20.0, 0.0, 10.0);
  return s;
}

struct CollisionResult {
  Momenta before, after;
  std::int64_t steps_in_contact = 0;
  int max_contacts = 0;
};

CollisionResult collide(System& s) {
  Simulation sim(s, single_thread());
  EXPECT_TRUE(sim.clusters());
  CollisionResult r;
  r.before = momenta(s, k_about);
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    sim.step(1);
    int touching = 0;
    for (std::size_t pr = 0; pr < s.contacts.size(); ++pr) touching += s.contacts.touching(pr) ? 1 : 0;
    r.max_contacts = std::max(r.max_contacts, touching);
    if (touching > 0) {
      touched = true;
      ++r.steps_in_contact;
    } else if (touched) {
      break;
    }
  }
  EXPECT_TRUE(touched);
  r.after = momenta(s, k_about);
  return r;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

std::vector<std::string> differing_entries(const KernelImage& a, const KernelImage& b) {
  std::vector<std::string> out;
  auto compare = [&](const auto& ma, const auto& mb) {
    for (const auto& [name, values] : ma) {
      const auto it = mb.find(name);
      if (it == mb.end() || !same_bits(values, it->second)) out.push_back(name);
    }
    for (const auto& [name, values] : mb) {
      if (!ma.contains(name)) out.push_back(name);
    }
  };
  compare(a.reals, b.reals);
  compare(a.integers, b.integers);
  return out;
}

/// A loose gas of `count` octahedral clusters with random velocities and spins.
System cluster_gas(std::int64_t count, std::uint64_t seed, const std::string& model = "hertz_mindlin") {
  RandomGasOptions gas;
  gas.count = count;
  gas.seed = seed;
  gas.solid_fraction = 0.3;
  gas.model = model;
  gas.shape = geom::octahedral_cluster();
  System system = random_gas(gas);
  graintrace::Rng rng(seed + 7);
  for (Vec3& v : system.particles.velocity) v = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
  for (Vec3& w : system.particles.angular_velocity) w = Vec3(rng.normal(), rng.normal(), rng.normal()) * 50.0;
  return system;
}

SimulationOptions gas_options(int threads, bool governed = false) {
  SimulationOptions o;
  o.threads = threads;
  o.adapt_threads = governed;  // governed: the count changes between steps, every few steps
  o.thread_governor = {1, 3, 5, 7, 0.03};
  o.reorder_interval = 2;
  o.local_damping = 0.2;
  o.check_interval = 50;
  return o;
}

TriaxialServo::Options servo_options(double dt) { return {-1.0e-4 / dt, 100e3, 3.0 * dt, 1.5e-4 / dt, true}; }

}  // namespace

TEST(Clusters, ElasticCollisionConservesMomentaAndEnergy) {
  System s = colliding_pair("hertz_mindlin", 0.0);
  const CollisionResult r = collide(s);
  const double scale = s.particles.mass[0] * 0.2 * 3.0 * k_size;  // m v d
  const double dp = (r.after.linear - r.before.linear).norm() / (s.particles.mass[0] * 0.2);
  const double dl = (r.after.angular - r.before.angular).norm() / scale;
  const double de = std::abs(r.after.energy - r.before.energy) / r.before.energy;
  std::printf("elastic cluster collision: %lld steps in contact, up to %d member contacts; |dp|/(m v) = %.2e, "
              "|dL|/(m v d) = %.2e, |dE|/E = %.2e\n",
              static_cast<long long>(r.steps_in_contact), r.max_contacts, dp, dl, de);
  EXPECT_GT(r.steps_in_contact, 20);
  EXPECT_GE(r.max_contacts, 2);
  EXPECT_LT(dp, 1e-12);
  EXPECT_LT(dl, 1e-12);
  EXPECT_LT(de, 1e-3);
  // The collision changed the spins (torques from member contacts reached the bodies).
  EXPECT_GT((s.particles.angular_velocity[0] - Vec3(0.0, 30.0, -50.0)).norm(), 10.0);
}

TEST(Clusters, FrictionalCollisionConservesMomenta) {
  for (const std::string model : {"hertz_mindlin", "jager"}) {
    System s = colliding_pair(model, 0.6);
    const CollisionResult r = collide(s);
    const double scale = s.particles.mass[0] * 0.2 * 3.0 * k_size;
    EXPECT_LT((r.after.linear - r.before.linear).norm() / (s.particles.mass[0] * 0.2), 1e-12) << model;
    EXPECT_LT((r.after.angular - r.before.angular).norm() / scale, 1e-12) << model;
    EXPECT_LE(r.after.energy, r.before.energy * (1.0 + 1e-3)) << model;
  }
}

TEST(Clusters, ContactsJoinMembersOfDifferentParticlesAndStressUsesBodyCentres) {
  System s = cluster_gas(300, 5);
  Simulation sim(s, gas_options(1));
  TriaxialServo servo(servo_options(sim.time_step()));
  sim.set_controller(&servo);
  sim.step(1500);
  const MemberLayout members = member_layout(s);
  std::size_t touching = 0;
  for (std::size_t pr = 0; pr < s.contacts.size(); ++pr) {
    EXPECT_NE(members.body[static_cast<std::size_t>(s.contacts.first[pr])],
              members.body[static_cast<std::size_t>(s.contacts.second[pr])]);
    touching += s.contacts.touching(pr) ? 1 : 0;
  }
  ASSERT_GT(touching, 100u);
  const Mat3 direct = contact_stress(s);  // diagnostics: sum over contacts of (x_q - x_p) (x) f / V
  const Mat3 kernel = sim.contact_stress();
  EXPECT_LT((direct - kernel).norm(), 1e-12 * direct.norm());
  // Records carry the sub-sphere indices and body-centre branches.
  const std::vector<ContactRecord> records = contact_records(s);
  ASSERT_EQ(records.size(), touching);
  for (const ContactRecord& r : records) {
    EXPECT_LT(r.first_id, r.second_id);
    EXPECT_GE(r.first_sub, 0);
    EXPECT_LT(r.second_sub, 7);
  }
}

TEST(Clusters, SameBitsForOneAndTwoThreads) {
  auto run = [](int threads, bool governed = false) {
    System s = cluster_gas(700, 11);
    Simulation sim(s, gas_options(threads, governed));
    TriaxialServo servo(servo_options(sim.time_step()));
    sim.set_controller(&servo);
    sim.step(600);
    EXPECT_GT(s.contacts.size(), 2048u);  // several force-loop chunks of 1024 pairs
    EXPECT_GT(s.particles.size(), 512u); // several body chunks of 512
    return capture(sim);
  };
  const KernelImage one = run(1);
  const KernelImage two = run(2);
  EXPECT_TRUE(differing_entries(one, two).empty());
  const KernelImage changing = run(2, true);  // the thread governor switching every few steps
  EXPECT_TRUE(differing_entries(one, changing).empty());
}

TEST(Clusters, CheckpointResumeGivesTheSameBits) {
  constexpr std::int64_t steps = 800;
  const std::string model = "jager";
  auto make = [&](System& s) {
    auto sim = std::make_unique<Simulation>(s, gas_options(1));
    return sim;
  };
  System reference = cluster_gas(250, 17, model);
  auto ref_sim = make(reference);
  TriaxialServo ref_servo(servo_options(ref_sim->time_step()));
  ref_sim->set_controller(&ref_servo);
  ContactEventRecorder ref_journal;
  ref_sim->set_observer(&ref_journal);
  ref_sim->step(steps / 2);
  const KernelImage middle = capture(*ref_sim);
  const std::size_t events_at_capture = ref_journal.events().size();
  ref_sim->step(steps / 2);
  const std::int64_t rebuilds = ref_sim->rebuild_count();

  System resumed = cluster_gas(250, 17, model);
  auto sim = make(resumed);
  restore(*sim, middle);
  TriaxialServo servo(servo_options(sim->time_step()));
  sim->set_controller(&servo);
  ContactEventRecorder journal;
  sim->set_observer(&journal);
  sim->step(steps / 2);
  EXPECT_GT(rebuilds, 4);
  const std::vector<std::string> diff = differing_entries(capture(*ref_sim), capture(*sim));
  EXPECT_TRUE(diff.empty()) << (diff.empty() ? "" : diff.front());
  ASSERT_EQ(journal.events().size(), ref_journal.events().size() - events_at_capture);
  for (std::size_t k = 0; k < journal.events().size(); ++k) {
    const ContactEvent& a = journal.events()[k];
    const ContactEvent& b = ref_journal.events()[events_at_capture + k];
    EXPECT_EQ(a.first_id, b.first_id);
    EXPECT_EQ(a.first_sub, b.first_sub);
    EXPECT_EQ(a.second_sub, b.second_sub);
    EXPECT_EQ(a.normal_force, b.normal_force);
  }
}

TEST(Clusters, SphereScenesStayOnTheSpherePath) {
  System s = two_spheres(geom::PeriodicCell::box(1e-3, 1e-3, 1e-3), Vec3(3e-4, 5e-4, 5e-4), Vec3(4.6e-4, 5e-4, 5e-4));
  Simulation sim(s, single_thread());
  EXPECT_FALSE(sim.clusters());
  EXPECT_EQ(sim.contact_rows(), 2u);
}
