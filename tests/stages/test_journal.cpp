// The contact journal of sphere clusters (stages::Journal, strong state of the particle pair)
// resumed from a checkpoint: three octahedral clusters in a row, the first pair pressed hard
// (strong from the start), the second lightly; they push apart under their own elastic
// forces, and the journal checks less often than they take to part. A run stopped halfway, its kernel image restored into a fresh Simulation and its
// journal read back into a journal built on the input state (as gt-triax resumes), writes
// the same journal bit for bit as the uninterrupted run, including the strong pair's
// crossing to weak just before its last contact parts, whose threshold is the one the pair
// was judged strong against at the start (not 0).
#include <graintrace/contact/registry.hpp>
#include <graintrace/dem/checkpoint.hpp>
#include <graintrace/dem/dem.hpp>
#include <graintrace/geom/shape.hpp>
#include <graintrace/io/h5.hpp>
#include <graintrace/stages/triax_records.hpp>
#include <graintrace_test/scratch.hpp>
#include <gtest/gtest.h>

#include <cstring>

using namespace graintrace;

namespace {

constexpr double k_size = 0.0825e-3;  ///< nominal radius, m

/// Clusters 0, 1, 2 on the x axis: 0's +x satellite overlaps 1's -x satellite by 0.003 size,
/// 1's +x satellite overlaps 2's -x one by 0.001 size (satellites 0.6 at 0.64: touching at a
/// centre distance of 2.48 size). Nothing else touches.
dem::System row_of_three() {
  dem::System s;
  const double side = 40.0 * k_size;
  s.cell = geom::PeriodicCell::box(side, side, side);
  s.set_law(contact::make_law("hertz_mindlin", {{"friction", 0.6}}, "test"));
  const std::int32_t cluster = s.shapes.add(geom::octahedral_cluster());
  const geom::Vec3 start = geom::Vec3::Constant(10.0 * k_size);
  s.add_particle(0, cluster, k_size, start, geom::Quat::Identity());
  s.add_particle(1, cluster, k_size, start + geom::Vec3(2.477 * k_size, 0, 0), geom::Quat::Identity());
  s.add_particle(2, cluster, k_size, start + geom::Vec3((2.477 + 2.479) * k_size, 0, 0), geom::Quat::Identity());
  return s;
}

dem::SimulationOptions options() {
  dem::SimulationOptions o;
  o.threads = 1;
  return o;
}

/// Checks every k_interval steps, longer than the whole run: the pressed pair is still
/// recorded strong when its contact parts, so the journal writes its pair-end weak row.
constexpr std::int64_t k_interval = 1000000;

/// Runs `steps` steps, checking at multiples of k_interval as gt-triax's loop does.
void advance(dem::Simulation& sim, const dem::System& s, stages::Journal& journal, std::int64_t steps) {
  for (std::int64_t k = 0; k < steps; ++k) {
    sim.step(1);
    if (s.step % k_interval == 0) journal.check();
  }
}

int touching(const dem::System& s) {
  int n = 0;
  for (std::size_t p = 0; p < s.contacts.size(); ++p) n += s.contacts.touching(p) ? 1 : 0;
  return n;
}

template <class T>
std::vector<T> column(const io::Group& g, const std::string& name) {
  return g.read<T>(name);
}

}  // namespace

TEST(ClusterJournal, ResumedFromACheckpointWritesTheSameRowsAsTheUninterruptedRun) {
  const auto scratch = graintrace::test::process_scratch_dir();
  // Uninterrupted: until the pressed pair has parted, and 50 steps more.
  dem::System s1 = row_of_three();
  const geom::Mat3 reference = s1.cell.lattice();
  dem::Simulation sim1(s1, options());
  sim1.refresh();
  ASSERT_TRUE(sim1.clusters());
  ASSERT_EQ(touching(s1), 2);
  stages::Journal j1(s1, reference, 1.0, k_interval);
  sim1.set_observer(&j1);
  std::int64_t parted = 0;
  while (touching(s1) == 2 && parted < k_interval - 100) {
    advance(sim1, s1, j1, 1);
    ++parted;
  }
  ASSERT_LT(parted, k_interval - 100) << "the clusters never parted";
  ASSERT_GT(parted, 20) << "too few steps to stop halfway";
  const std::int64_t total = parted + 50, stop = parted / 2;
  advance(sim1, s1, j1, total - parted);

  // Stopped at `stop`: the kernel image and the journal's records written, as a checkpoint.
  dem::System s2 = row_of_three();
  dem::Simulation sim2(s2, options());
  sim2.refresh();
  stages::Journal j2(s2, reference, 1.0, k_interval);
  sim2.set_observer(&j2);
  advance(sim2, s2, j2, stop);
  const dem::KernelImage image = dem::capture(sim2);
  const auto records = (scratch / "cluster-journal-records.h5").string();
  {
    io::File file = io::File::create(records);
    j2.write(file.root().create_group("records"));
  }
  // Resumed: a journal built on the input state, the image restored, the records read back.
  dem::System s3 = row_of_three();
  dem::Simulation sim3(s3, options());
  sim3.refresh();
  stages::Journal j3(s3, reference, 1.0, k_interval);
  dem::restore(sim3, image);
  {
    const io::File file = io::File::open_read(records);
    j3.read(file.root().open_group("records"));
  }
  sim3.set_observer(&j3);
  advance(sim3, s3, j3, total - stop);

  const auto out1 = (scratch / "cluster-journal-1.h5").string(), out3 = (scratch / "cluster-journal-3.h5").string();
  {
    io::File f1 = io::File::create(out1);
    j1.write(f1.root());
    io::File f3 = io::File::create(out3);
    j3.write(f3.root());
  }
  const io::File f1 = io::File::open_read(out1), f3 = io::File::open_read(out3);
  const io::Group a = f1.root().open_group("journal"), b = f3.root().open_group("journal");
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
  };
  for (const char* name : {"strain", "normal_force", "mean_normal_force", "initial/normal_force"})
    EXPECT_TRUE(same(column<double>(a, name), column<double>(b, name))) << name;
  for (const char* name : {"step", "particle_id", "initial/particle_id"})
    EXPECT_TRUE(same(column<std::int64_t>(a, name), column<std::int64_t>(b, name))) << name;
  for (const char* name : {"sub_sphere", "contact_count", "initial/sub_sphere"})
    EXPECT_TRUE(same(column<std::int32_t>(a, name), column<std::int32_t>(b, name))) << name;
  for (const char* name : {"kind", "initial/strong"})
    EXPECT_TRUE(same(column<std::uint8_t>(a, name), column<std::uint8_t>(b, name))) << name;

  // The case the resume must carry: pair (0, 1), strong from the start, crosses to weak just
  // before its contact's extinction, at the threshold of the start, after the stop.
  const auto kind = column<std::uint8_t>(a, "kind");
  const auto ids = column<std::int64_t>(a, "particle_id");
  const auto sub = column<std::int32_t>(a, "sub_sphere");
  const auto step = column<std::int64_t>(a, "step");
  const auto threshold = column<double>(a, "mean_normal_force");
  const auto strong0 = column<std::uint8_t>(a, "initial/strong");
  const auto ids0 = column<std::int64_t>(a, "initial/particle_id");
  const auto force0 = column<double>(a, "initial/normal_force");
  ASSERT_EQ(strong0.size(), 2U);
  const std::size_t pressed = ids0[0] == 0 ? 0 : 1;
  EXPECT_EQ(strong0[pressed], 1);
  EXPECT_EQ(strong0[1 - pressed], 0);
  // The pairs' mean total at the start: each pair has one contact.
  const double start_threshold = 0.5 * (force0[0] + force0[1]);
  bool found = false;
  for (std::size_t k = 0; k + 1 < kind.size(); ++k)
    if (kind[k] == 3 && ids[2 * k] == 0 && ids[2 * k + 1] == 1 && sub[2 * k] == -1 && kind[k + 1] == 1) {
      found = true;
      EXPECT_GT(step[k], stop) << "the pair parted before the stop: the resume did not carry it";
      EXPECT_NEAR(threshold[k], start_threshold, 1e-12 * start_threshold);
    }
  EXPECT_TRUE(found) << "no pair-end weak row of pair (0, 1)";
}
