// Checkpoint / restart (checkpoint.hpp): a run interrupted at step k, captured into a
// KernelImage, rebuilt from scratch (fresh System from the same initial data, fresh Simulation),
// restored and continued to step N gives the same bits as the uninterrupted run: every particle
// array, the contact store with history, the cell, the energy ledger, the kernel's internal state
// and the event journal after k. The scene is a random gas compressed through jamming by the
// TriaxialServo with an observer attached, crossing many neighbour rebuilds and spatial reorders
// after every capture point. Captures: mid-run, just after a rebuild, just before one, and
// before the first step. Source: DESIGN.md §6 ("a resumed run gives the same bits").
#include "support.hpp"

#include <gtest/gtest.h>

#include <graintrace/core/error.hpp>
#include <graintrace/core/rng.hpp>

#include <cstring>
#include <memory>
#include <optional>

using namespace graintrace::dem;
using namespace graintrace::dem::testing;

namespace {

constexpr std::int64_t k_steps = 2000;  ///< N

/// The "input file": the same gas with the same random velocities every time.
System initial_scene() {
  RandomGasOptions gas;
  gas.count = 700;
  gas.seed = 23;
  gas.solid_fraction = 0.35;
  System system = random_gas(gas);
  graintrace::Rng rng(9);
  for (Vec3& v : system.particles.velocity) v = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
  for (Vec3& w : system.particles.angular_velocity) w = Vec3(rng.normal(), rng.normal(), rng.normal()) * 50.0;
  return system;
}

SimulationOptions options() {
  SimulationOptions o;
  o.threads = 1;
  o.reorder_interval = 2;
  o.local_damping = 0.2;
  o.check_interval = 50;
  return o;
}

TriaxialServo::Options servo_options(double dt) { return {-1.0e-4 / dt, 100e3, 3.0 * dt, 1.5e-4 / dt, true}; }

/// A run in progress: the System, its Simulation, the servo and the journal.
struct ResumableRun {
  std::unique_ptr<System> system;
  std::unique_ptr<Simulation> sim;
  std::unique_ptr<TriaxialServo> servo;
  ContactEventRecorder journal;

  ResumableRun() : system(std::make_unique<System>(initial_scene())), sim(std::make_unique<Simulation>(*system, options())) {
    servo = std::make_unique<TriaxialServo>(servo_options(sim->time_step()));
    sim->set_controller(servo.get());
    sim->set_observer(&journal);
  }
};

/// Names of the entries whose bits differ (or that one image lacks).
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

bool same_event(const ContactEvent& a, const ContactEvent& b) {
  return a.kind == b.kind && a.step == b.step && std::memcmp(&a.time, &b.time, sizeof(double)) == 0 &&
         a.first_id == b.first_id && a.second_id == b.second_id &&
         std::memcmp(&a.normal_force, &b.normal_force, sizeof(double)) == 0 &&
         std::memcmp(a.normal.data(), b.normal.data(), 3 * sizeof(double)) == 0;
}

void expect_same_system(const System& a, const System& b) {
  const Particles& pa = a.particles;
  const Particles& pb = b.particles;
  EXPECT_TRUE(same_bits(pa.id, pb.id));
  EXPECT_TRUE(same_bits(pa.radius, pb.radius));
  EXPECT_TRUE(same_bits(pa.mass, pb.mass));
  EXPECT_TRUE(same_bits(pa.position, pb.position));
  EXPECT_TRUE(same_bits(pa.velocity, pb.velocity));
  EXPECT_TRUE(same_bits(pa.angular_velocity, pb.angular_velocity));
  EXPECT_TRUE(same_bits(pa.orientation, pb.orientation));
  EXPECT_TRUE(same_bits(pa.force, pb.force));
  EXPECT_TRUE(same_bits(pa.torque, pb.torque));
  const ContactStore& ca = a.contacts;
  const ContactStore& cb = b.contacts;
  EXPECT_TRUE(same_bits(ca.first, cb.first));
  EXPECT_TRUE(same_bits(ca.second, cb.second));
  EXPECT_TRUE(same_bits(ca.image, cb.image));
  EXPECT_TRUE(same_bits(ca.history, cb.history));
  EXPECT_TRUE(same_bits(ca.force, cb.force));
  EXPECT_TRUE(same_bits(ca.normal_force, cb.normal_force));
  EXPECT_TRUE(same_bits(ca.flags, cb.flags));
  const EnergyLedger& ea = a.energy;
  const EnergyLedger& eb = b.energy;
  EXPECT_EQ(std::memcmp(&ea.initial_energy, &eb.initial_energy, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&ea.boundary_work, &eb.boundary_work, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&ea.friction_work, &eb.friction_work, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&ea.damping_work, &eb.damping_work, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&ea.local_damping_work, &eb.local_damping_work, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.cell.lattice().data(), b.cell.lattice().data(), 9 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.cell.velocity_gradient().data(), b.cell.velocity_gradient().data(), 9 * sizeof(double)), 0);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof(double)), 0);
}

/// One capture point of the uninterrupted run.
struct Capture {
  const char* what;
  std::int64_t step;
  std::int64_t rebuilds;     ///< rebuild count at the capture
  std::vector<std::int64_t> ids;  ///< row order at the capture
  KernelImage image;
};

/// The uninterrupted run with its capture points, computed once for all tests.
struct Reference {
  std::unique_ptr<ResumableRun> run;
  KernelImage final_image;
  std::vector<Capture> captures;
};

const Reference& reference() {
  static const Reference ref = [] {
    Reference r;
    r.run = std::make_unique<ResumableRun>();
    ResumableRun& a = *r.run;
    r.captures.push_back({"before the first step", 0, 0, a.system->particles.id, capture(*a.sim)});
    std::optional<Capture> previous;  // the last step's capture, while looking for a rebuild
    bool have_after = false;
    bool have_before = false;
    for (std::int64_t k = 1; k <= k_steps; ++k) {
      const std::int64_t rebuilds = a.sim->rebuild_count();
      a.sim->step(1);
      const bool rebuilt = a.sim->rebuild_count() != rebuilds;
      if (k == 700) r.captures.push_back({"mid-run", k, a.sim->rebuild_count(), a.system->particles.id, capture(*a.sim)});
      if (!have_after && rebuilt && k > k_steps / 3) {
        r.captures.push_back({"just after a rebuild", k, a.sim->rebuild_count(), a.system->particles.id, capture(*a.sim)});
        have_after = true;
      }
      if (!have_before && k > k_steps / 2) {
        if (rebuilt && previous && previous->step == k - 1) {
          r.captures.push_back(std::move(*previous));
          have_before = true;
        } else {
          previous = Capture{"just before a rebuild", k, a.sim->rebuild_count(), a.system->particles.id,
                             capture(*a.sim)};
        }
      }
    }
    r.final_image = capture(*a.sim);
    return r;
  }();
  return ref;
}

void check_resume(const Capture& c) {
  SCOPED_TRACE(std::string("capture ") + c.what + " at step " + std::to_string(c.step));
  const Reference& ref = reference();
  const ResumableRun& a = *ref.run;
  // The rest of the uninterrupted run must cross rebuilds and at least one reorder.
  EXPECT_GE(a.sim->rebuild_count() - c.rebuilds, 4);
  EXPECT_NE(c.ids, a.system->particles.id) << "no spatial reorder after the capture";

  ResumableRun b;  // fresh System from the initial data, fresh Simulation
  restore(*b.sim, c.image);
  EXPECT_TRUE(differing_entries(capture(*b.sim), c.image).empty()) << "capture(restore(image)) != image";
  b.sim->step(k_steps - c.step);

  expect_same_system(*a.system, *b.system);
  const std::vector<std::string> differ = differing_entries(ref.final_image, capture(*b.sim));
  EXPECT_TRUE(differ.empty()) << "first differing entry: " << (differ.empty() ? "" : differ.front());

  std::vector<ContactEvent> after;
  for (const ContactEvent& e : a.journal.events()) {
    if (e.step > c.step) after.push_back(e);
  }
  std::vector<ContactEvent> resumed;  // a capture before the first step also replays step 0's events
  for (const ContactEvent& e : b.journal.events()) {
    if (e.step > c.step) resumed.push_back(e);
  }
  ASSERT_EQ(after.size(), resumed.size());
  EXPECT_GT(after.size(), 50u);
  bool same = true;
  for (std::size_t k = 0; k < after.size(); ++k) same = same && same_event(after[k], resumed[k]);
  EXPECT_TRUE(same) << "event streams after the capture differ";
}

const Capture& find_capture(const std::string& what) {
  for (const Capture& c : reference().captures) {
    if (what == c.what) return c;
  }
  ADD_FAILURE() << "the reference run has no capture " << what;
  return reference().captures.front();
}

}  // namespace

TEST(Checkpoint, ReferenceRunIsLoadedAndReordered) {
  const Reference& ref = reference();
  ASSERT_EQ(ref.captures.size(), 4u);
  EXPECT_GT(ref.run->sim->rebuild_count(), 15);
  std::size_t touching = 0;
  for (std::size_t k = 0; k < ref.run->system->contacts.size(); ++k) touching += ref.run->system->contacts.touching(k);
  EXPECT_GT(touching, 300u) << "the packing should be jammed by the end";
}

TEST(Checkpoint, ResumeMidRunBitIdentical) { check_resume(find_capture("mid-run")); }
TEST(Checkpoint, ResumeJustAfterRebuildBitIdentical) { check_resume(find_capture("just after a rebuild")); }
TEST(Checkpoint, ResumeJustBeforeRebuildBitIdentical) { check_resume(find_capture("just before a rebuild")); }
TEST(Checkpoint, ResumeBeforeFirstStepBitIdentical) { check_resume(find_capture("before the first step")); }

TEST(Checkpoint, ImageHoldsPlainArrays) {
  const KernelImage& image = find_capture("mid-run").image;
  const std::size_t n = 700;
  EXPECT_EQ(image.integers.at("checkpoint/version").at(0), k_kernel_image_version);
  EXPECT_EQ(image.integers.at("particles/id").size(), n);
  EXPECT_EQ(image.reals.at("particles/position").size(), 3 * n);
  EXPECT_EQ(image.reals.at("particles/orientation").size(), 4 * n);
  EXPECT_EQ(image.reals.at("cell/lattice").size(), 9u);
  EXPECT_EQ(image.reals.at("contacts/history").size(), 3 * image.integers.at("contacts/first").size());  // hertz_mindlin
  EXPECT_EQ(image.integers.at("simulation/started").at(0), 1);
}

TEST(Checkpoint, RestoreRefusesAMismatchedImage) {
  KernelImage image = find_capture("mid-run").image;
  System other = two_spheres(geom::PeriodicCell::box(1e-2, 1e-2, 1e-2), Vec3(1e-3, 1e-3, 1e-3), Vec3(5e-3, 5e-3, 5e-3));
  Simulation sim(other, single_thread());
  EXPECT_THROW(restore(sim, image), graintrace::Error);

  ResumableRun fresh;
  image.reals.erase("simulation/build_position");
  try {
    restore(*fresh.sim, image);
    ADD_FAILURE() << "restore accepted an image without simulation/build_position";
  } catch (const graintrace::Error& e) {
    EXPECT_NE(std::string(e.what()).find("simulation/build_position"), std::string::npos) << e.what();
  }
}
