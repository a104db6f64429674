// gt-lammps end to end (issue 12 §1): the same loading as gt-triax run by LAMMPS over MPI.
// - Reference: gt-triax on the same state, same model (hertz_mindlin), same dt and skin, the
//   lateral servo's feedback switched off in both (relaxation_time 1e30 s: L22 = L33 = rate/2,
//   the constant-volume feed-forward, so the servos' different laws do not enter) and a state
//   without tangential history (compacted frictionless: a LAMMPS data file cannot carry pair
//   history). Tolerance: p, q and Z at every series row of the first 2000 steps to 1e-6
//   relative (q relative to p, as q starts near 0).
// - The LAMMPS-made file validates, its journal balances (initial + created - broken = final),
//   and gt-journal, gt-kinematics, gt-graph and gt-report run on it.
// - Errors: no LAMMPS (exit 2, naming the key), jager (exit 2, naming 'model'), LAMMPS's own
//   ERROR line quoted with exit 4.
// The tests skip with a message when lmp or mpirun is absent (scripts/setup-extras.sh installs
// them; CI does).
#include <graintrace/io/h5.hpp>
#include <graintrace/io/schema.hpp>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "stage_runner.hpp"

namespace fs = std::filesystem;
using namespace graintrace;
using namespace stage_tests;

namespace {

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / name).c_str(), X_OK) == 0) return true;
  return false;
}

#define SKIP_WITHOUT_LAMMPS()                                                                               \
  do {                                                                                                      \
    if (!on_path("lmp") || !on_path("mpirun"))                                                              \
      GTEST_SKIP() << "LAMMPS (lmp) or mpirun not on PATH: scripts/setup-extras.sh installs the Debian "    \
                      "packages lammps and openmpi-bin";                                                    \
  } while (0)

/// A 150-sphere state compacted without friction: no tangential history (made once).
const std::string& frictionless() {
  static const std::string name = [] {
    const auto cache = graintrace::test::process_scratch_dir();
    const std::string state = (cache / "c150_mu0.h5").string();
    const Result r = run("gt-compact -i " + compacted_packing() + " -o " + state + " --threads 1 --set friction=0");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return state;
  }();
  return name;
}

// Both loadings: friction 0.6 from the frictionless state (contact_override), axial rate
// 20 s-1, the servo's feedback off, series every 100 steps, one snapshot pair at 0.
const std::string k_common =
    " --threads 1 --set friction=0.6 --set contact_override=true --set axial_strain_rate=20 "
    "--set relaxation_time=1e30 --set final_strain=0.0003 --set series_interval=100 "
    "--set 'snapshot_strains=[0.0, 0.0001]' --set snapshot_increment=0.00002";

struct Series {
  std::vector<std::int64_t> step, contacts;
  std::vector<double> p, q, z;
};
Series read_series(const fs::path& path) {
  const io::File file = io::open_checked(path.string(), {"graintrace.triax"});
  const io::Group root = file.root();
  return {root.read<std::int64_t>("series/step"), root.read<std::int64_t>("series/contact_count"),
          root.read<double>("series/pressure"), root.read<double>("series/deviator_stress"),
          root.read<double>("series/coordination")};
}

/// The LAMMPS-made file of the comparison (made once per process: the other tests reuse it).
const fs::path& lammps_file() {
  static const fs::path path = [] {
    const fs::path out = graintrace::test::process_scratch_dir() / "lammps150.h5";
    const Result r = run("gt-lammps -i " + frictionless() + " -o " + out.string() + k_common + " --set ranks=2");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }();
  return path;
}

}  // namespace

TEST(Lammps, AgreesWithTriaxOnPQAndZOverTheFirst2000Steps) {
  SKIP_WITHOUT_LAMMPS();
  const Result triax = run("gt-triax -i " + frictionless() + " -o triax.h5" + k_common +
                           " --set servo_integral_time=0 --set servo_filter_time=0 --set track_count=0");
  ASSERT_EQ(triax.exit_code, 0) << triax.err;
  ASSERT_TRUE(fs::exists(lammps_file()));
  const Series a = read_series(work_dir() / "triax.h5");
  const Series b = read_series(lammps_file());
  ASSERT_GE(a.step.size(), 21u);
  ASSERT_GE(b.step.size(), 21u);
  std::size_t compared = 0;
  double worst_p = 0, worst_q = 0, worst_z = 0;
  for (std::size_t k = 0; k < a.step.size() && k < b.step.size(); ++k) {
    ASSERT_EQ(a.step[k], b.step[k]) << "row " << k;
    if (a.step[k] - a.step.front() > 2000) break;
    worst_p = std::max(worst_p, std::abs(b.p[k] - a.p[k]) / a.p[k]);
    worst_q = std::max(worst_q, std::abs(b.q[k] - a.q[k]) / a.p[k]);
    worst_z = std::max(worst_z, std::abs(b.z[k] - a.z[k]) / a.z[k]);
    EXPECT_NEAR(b.p[k], a.p[k], 1e-6 * a.p[k]) << "p at step " << a.step[k];
    EXPECT_NEAR(b.q[k], a.q[k], 1e-6 * a.p[k]) << "q at step " << a.step[k];
    EXPECT_NEAR(b.z[k], a.z[k], 1e-6 * a.z[k]) << "Z at step " << a.step[k];
    ++compared;
  }
  EXPECT_EQ(compared, 21u);  // steps 0, 100, ..., 2000
  // The loading did something the comparison can see: q grew from ~0 and contacts changed.
  EXPECT_GT(std::abs(a.q[20]), 1e-3 * a.p[20]);
  std::cout << "gt-lammps vs gt-triax over 2000 steps: max |dp|/p " << worst_p << ", max |dq|/p " << worst_q
            << ", max |dZ|/Z " << worst_z << "\n";
}

TEST(Lammps, FileValidatesJournalBalancesAndDownstreamStagesRun) {
  SKIP_WITHOUT_LAMMPS();
  ASSERT_TRUE(fs::exists(lammps_file()));
  {
    const io::File file = io::open_checked(lammps_file().string(), {"graintrace.triax"});
    const io::Group root = file.root();
    const auto kind = root.read<std::uint8_t>("journal/kind");
    const auto created = std::count(kind.begin(), kind.end(), 0);
    const auto broken = std::count(kind.begin(), kind.end(), 1);
    const auto initial = static_cast<long>(root.dataset_shape("journal/initial/normal_force")[0]);
    const auto final_contacts = static_cast<long>(root.dataset_shape("contacts/particle_id")[0]);
    EXPECT_EQ(initial + created - broken, final_contacts);
    EXPECT_GT(created + broken, 0);
    EXPECT_EQ(std::count(kind.begin(), kind.end(), 2), 0);  // pair/tracker records no crossings
    EXPECT_EQ(root.open_group("snapshots").children().size(), 4u);
    EXPECT_TRUE(root.has("lammps"));
  }
  const std::string in = " -i " + lammps_file().string();
  const Result journal = run("gt-journal" + in + " -o journal.h5 --set strong_reference_strain=0.0001");
  EXPECT_EQ(journal.exit_code, 0) << journal.err;
  const Result kinematics = run("gt-kinematics" + in + " -o kinematics.h5");
  EXPECT_EQ(kinematics.exit_code, 0) << kinematics.err;
  const Result graph = run("gt-graph" + in + " -o graph.h5 --set 'chi_strains=[0.0, 0.0001]' --set chain_reference_strain=0.0001");
  EXPECT_EQ(graph.exit_code, 0) << graph.err;
  if (journal.exit_code == 0 && kinematics.exit_code == 0 && graph.exit_code == 0) {
    const Result report = run("gt-report -i " + frictionless() + in + " -i journal.h5 -i kinematics.h5 -i graph.h5 -o report/index.html");
    EXPECT_EQ(report.exit_code, 0) << report.err;
  }
}

TEST(Lammps, RefusesMissingLammpsAndJagerWithExit2) {
  const Result missing = run("gt-lammps -i " + compacted() + " -o never.h5 --set lammps=/nonexistent/lmp");
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_NE(missing.err.find("key 'lammps'"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("apt-get install lammps"), std::string::npos) << missing.err;
  SKIP_WITHOUT_LAMMPS();
  const Result jager = run("gt-lammps -i " + compacted() + " -o never.h5 --set model=jager --set contact_override=true");
  EXPECT_EQ(jager.exit_code, 2) << jager.err;
  EXPECT_NE(jager.err.find("key 'model'"), std::string::npos) << jager.err;
  EXPECT_NE(jager.err.find("Jaeger"), std::string::npos) << jager.err;
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
}

TEST(Lammps, QuotesLammpsOwnErrorLineWithExit4) {
  SKIP_WITHOUT_LAMMPS();
  // The real LAMMPS, given a command-line option it does not know: its own ERROR line.
  const fs::path wrapper = work_dir() / "lmp-bad-option";
  {
    std::ofstream w(wrapper);
    w << "#!/bin/sh\nexec lmp -no-such-option \"$@\"\n";
  }
  ::chmod(wrapper.c_str(), 0755);
  const Result r = run("gt-lammps -i " + frictionless() + " -o never.h5" + k_common + " --set lammps=" + wrapper.string());
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("ERROR: Invalid command-line argument"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
}
