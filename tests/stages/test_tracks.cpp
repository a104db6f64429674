// Contact tracks of gt-triax (stages/tracks.hpp): a tiny triaxial run whose window opens at
// the start of loading, so contacts are created in it; the output validates against
// graintrace.triax and each track is checked against what it must hold by construction
// (samples in step order, contact points on the particle surfaces, a = sqrt(R* delta),
// increments equal to the differences of the stored states), and a killed run resumed from
// its checkpoint writes the same tracks bit for bit.
#include <graintrace/io/h5.hpp>
#include <graintrace/io/schema.hpp>
#include <gtest/gtest.h>

#include "stage_runner.hpp"
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace graintrace;

using namespace stage_tests;

namespace {

constexpr int k_track_count = 6;
const std::string k_track_args = " --threads 1 --set final_strain=0.004 --set 'snapshot_strains=[0.0]' "
                                 "--set 'track_window=[0.0, 0.002]' --set track_count=6 --set track_interval=20";

// The uninterrupted tracked run, made once.
const std::string& tracked() {
  static const std::string name = [] {
    const std::string path = (graintrace::test::process_scratch_dir() / "tracked.h5").string();
    const Result r = run("gt-triax -i " + compacted() + k_track_args + " -o " + path + " --set checkpoint_minutes=0");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return path;
  }();
  return name;
}

double norm(const std::vector<double>& v, std::size_t at) {
  return std::sqrt(v[at] * v[at] + v[at + 1] * v[at + 1] + v[at + 2] * v[at + 2]);
}

// What every track holds by construction; returns its elapsed strain.
double check_track(const io::Group& t) {
  const double created = t.real_attribute("created_strain"), ended = t.real_attribute("ended_strain");
  EXPECT_GE(created, 0.0);
  EXPECT_LE(created, 0.002) << "created outside the window";
  EXPECT_GT(ended, created);
  const auto ids = t.real_list_attribute("particle_id");
  EXPECT_EQ(ids.size(), 2u);
  if (ids.size() == 2) {
    EXPECT_LT(ids[0], ids[1]);
  }
  const auto radius = t.real_list_attribute("radius");
  const auto step = t.read<std::int64_t>("step");
  const auto strain = t.read<double>("strain");
  const auto overlap = t.read<double>("overlap");
  const auto contact_radius = t.read<double>("contact_radius");
  const auto body_point = t.read<double>("body_point");
  const auto point = t.read<double>("contact_point");
  const auto normal = t.read<double>("normal");
  const auto position = t.read<double>("position");
  const auto displacement = t.read<double>("displacement_increment");
  const auto rotation = t.read<double>("rotation_increment");
  const std::size_t n = step.size();
  EXPECT_GE(n, 1u);
  if (n == 0) return 0;
  EXPECT_EQ(step.front(), t.integer_attribute("created_step"));
  EXPECT_EQ(strain.front(), created);
  if (t.integer_attribute("censored") != 0) {
    EXPECT_EQ(strain.back(), ended);
  } else {
    EXPECT_LT(strain.back(), ended) << "a broken track ends at the first sample that found it apart";
  }
  const double reduced = radius[0] * radius[1] / (radius[0] + radius[1]);
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    if (i > 0) {
      EXPECT_GT(step[i], step[i - 1]);
      EXPECT_GE(strain[i], strain[i - 1]);
    }
    EXPECT_GT(overlap[i], 0.0);
    // Patch radius a = sqrt(R* delta) (Hertz, Johnson 1985 eq. 4.23 with R* of the pair).
    EXPECT_NEAR(contact_radius[i], std::sqrt(reduced * overlap[i]), 1e-12 * radius[0]);
    // Body-frame contact points lie at radius - delta/2 from each centre (a rotation keeps length).
    for (int p = 0; p < 2; ++p) {
      const double reach = radius[p] - 0.5 * overlap[i];
      EXPECT_NEAR(norm(body_point, 3 * (2 * i + p)), reach, 1e-6 * reach) << "particle " << p;
    }
    // The centres' distance is R1 + R2 - delta along the normal; the world contact point
    // lies at R1 - delta/2 from the first centre.
    double distance2 = 0, along = 0, reach2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double l = position[6 * i + 3 + a] - position[6 * i + a];
      distance2 += l * l;
      along += l * normal[3 * i + a];
      const double c = point[3 * i + a] - position[6 * i + a];
      reach2 += c * c;
    }
    const double gap = radius[0] + radius[1] - overlap[i];
    EXPECT_NEAR(std::sqrt(distance2), gap, 1e-6 * gap);
    EXPECT_NEAR(along, gap, 1e-6 * gap);
    EXPECT_NEAR(std::sqrt(reach2), radius[0] - 0.5 * overlap[i], 1e-6 * radius[0]);
    // Increments are the differences of the stored (unwrapped) centres: no cell-sized jumps.
    for (int p = 0; p < 2; ++p)
      for (int a = 0; a < 3; ++a) {
        const std::size_t at = 6 * i + 3 * p + a;
        const double expected = i == 0 ? 0.0 : position[at] - position[at - 6];
        EXPECT_EQ(displacement[at], expected);
        EXPECT_LT(std::abs(displacement[at]), 0.2 * radius[p]);
        if (i == 0) {
          EXPECT_EQ(rotation[at], 0.0);
        }
        EXPECT_LT(std::abs(rotation[at]), 0.5);
      }
  }
  return ended - created;
}

// Checks every track of /tracks in `file`, longest first; returns how many there are and how many broke.
std::pair<std::size_t, std::size_t> check_tracks(const std::string& file_name, std::size_t most) {
  const io::File file = io::open_checked((work_dir() / file_name).string(), {"graintrace.triax"});
  const io::Group root = file.root();
  EXPECT_TRUE(root.has("tracks"));
  if (!root.has("tracks")) return {0, 0};
  const io::Group tracks = root.open_group("tracks");
  const std::size_t count = tracks.children().size();
  EXPECT_LE(count, most);
  EXPECT_EQ(tracks.integer_attribute("count"), static_cast<std::int64_t>(count));
  double previous_elapsed = 1e300;
  std::size_t broken = 0;
  for (std::size_t k = 0; k < count; ++k) {
    SCOPED_TRACE(file_name + " track " + std::to_string(k));
    const io::Group t = tracks.open_group(std::to_string(k));
    const double elapsed = check_track(t);
    EXPECT_LE(elapsed, previous_elapsed) << "tracks are written longest first";
    previous_elapsed = elapsed;
    if (t.integer_attribute("censored") == 0) ++broken;
  }
  return {count, broken};
}

}  // namespace

TEST(Tracks, TriaxRecordsTheLongestLivedContactsCreatedInTheWindow) {
  const auto [kept, kept_broken] = check_tracks(tracked(), k_track_count);
  EXPECT_EQ(kept, static_cast<std::size_t>(k_track_count));
  // Unbounded, the same run holds every contact created in the window, some of them broken
  // before the end; the bounded run's tracks are its longest ones, bit for bit.
  const Result r = run("gt-triax -i " + compacted() + k_track_args + " --set track_count=100000 -o all.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto [all, broken] = check_tracks("all.h5", 100000);
  EXPECT_GT(all, kept);
  EXPECT_GT(broken, 0u) << "no track broke: the broken-track checks did not run";
  for (std::size_t k = 0; k < kept; ++k) {
    const std::string group = "/tracks/" + std::to_string(k);
    const std::string diff = "h5diff " + (work_dir() / tracked()).string() + " " + (work_dir() / "all.h5").string() +
                             " " + group + " " + group + " > /dev/null";
    EXPECT_EQ(std::system(diff.c_str()), 0) << group << " differs from the unbounded run's";
  }
}

TEST(Tracks, OffWritesNoTracks) {
  const Result r = run("gt-triax -i " + compacted() + k_track_args + " --set track_count=0 --set final_strain=0.001 -o off.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File file = io::open_checked((work_dir() / "off.h5").string(), {"graintrace.triax"});
  EXPECT_FALSE(file.root().has("tracks"));
  const Result bad = run("gt-triax -i " + compacted() + " --set 'track_window=[0.002, 0.001]' -o never.h5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("track_window"), std::string::npos) << bad.err;
}

TEST(Tracks, KilledRunResumesWithTheSameTracks) {
  // As Programs.KilledTriaxResumesFromItsCheckpointBitForBit, with the window open from the
  // start so the checkpoint holds tracks being followed.
  const std::string reference = tracked();
  const auto checkpoint = work_dir() / "resumed.h5.checkpoint";
  fs::remove(checkpoint);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    fs::current_path(work_dir());
    const std::string program = std::string(GT_BIN_DIR) + "/gt-triax";
    const std::string input = compacted();
    execl(program.c_str(), program.c_str(), "-i", input.c_str(), "--threads", "1", "--set", "final_strain=0.004",
          "--set", "snapshot_strains=[0.0]", "--set", "track_window=[0.0, 0.002]", "--set", "track_count=6", "--set",
          "track_interval=20", "--set", "checkpoint_minutes=0.002", "--log-level", "off", "-o", "resumed.h5",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int k = 0; k < 3000 && !fs::exists(checkpoint); ++k) usleep(5000);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  ASSERT_TRUE(fs::exists(checkpoint));
  {
    const io::File saved = io::File::open_read(checkpoint);
    ASSERT_TRUE(saved.root().has("records/tracks/touching"));
    EXPECT_GT(saved.root().open_group("records/tracks").integer_attribute("count"), 0)
        << "the checkpoint was taken before any track was followed";
  }
  const Result resumed = run("gt-triax -i " + compacted() + k_track_args + " -o resumed.h5 --set checkpoint_minutes=0.002");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const std::string diff = "h5diff --exclude-path /provenance " + (work_dir() / reference).string() + " " +
                           (work_dir() / "resumed.h5").string() + " > /dev/null";
  EXPECT_EQ(std::system(diff.c_str()), 0) << "resumed output differs from the uninterrupted one";
}
