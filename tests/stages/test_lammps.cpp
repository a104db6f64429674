// gt-lammps end to end (issue 12 §1): the same loading as gt-triax run by LAMMPS over MPI.
// - Reference: gt-triax on the same state, same model (hertz_mindlin), same dt and skin, the
//   lateral servo's feedback switched off in both (relaxation_time 1e30 s: L22 = L33 = rate/2,
//   the constant-volume feed-forward, so the two servos' different laws do not enter), from a
//   state without tangential history (a LAMMPS data file cannot carry pair history): the
//   150-sphere compacted state stepped once with friction 0.
//   * friction 0 (normal Hertz, the deforming periodic cell, the integrator, the box and
//     velocity conventions): p, q and Z at every series row of the first 2000 steps agree to
//     1e-6 relative (q relative to p, as q starts near 0); measured: 3e-7 (p), 8e-7 (q/p), Z equal.
//   * friction 0.6 (adds mindlin_rescale/force against our hertz_mindlin): they do NOT agree to
//     1e-6; measured over 2000 steps: p to 1.2e-3, q to 3.9e-3 p, Z to 1.8e-2 (docs/lammps.md
//     gives the known causes). Tolerances here: p 3e-3, q 1e-2 p, Z 4e-2 over the first 2000
//     steps, and 1e-5 on p at step 100 (before the trajectories part).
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
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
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

/// The 150-sphere compacted state stepped once in a fixed cell with friction 0: its stored
/// tangential forces are capped to 0, so it holds no tangential history (made once).
const std::string& frictionless() {
  static const std::string name = [] {
    const auto cache = graintrace::test::process_scratch_dir();
    const std::string state = (cache / "c150_t0.h5").string();
    const Result r = run("gt-compact -i " + compacted() + " -o " + state +
                         " --threads 1 --set mode=fixed --set steps=1 --set friction=0 --set contact_override=true");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return state;
  }();
  return name;
}

// Both loadings: the friction is set (contact_override), axial rate 20 s-1, the servo's feedback
// off, series every 100 steps, two snapshot pairs; final_strain 5e-4 is 2109 steps here.
std::string common(double friction) {
  return " --threads 1 --set friction=" + std::to_string(friction) +
         " --set contact_override=true --set axial_strain_rate=20 --set relaxation_time=1e30 --set final_strain=0.0005 "
         "--set series_interval=100 --set 'snapshot_strains=[0.0, 0.0001]' --set snapshot_increment=0.00002";
}
const std::string k_triax_only = " --set servo_integral_time=0 --set servo_filter_time=0 --set track_count=0";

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

/// The LAMMPS-made file with friction 0.6 on 2 MPI ranks (made once; several tests read it).
const fs::path& lammps_file() {
  static const fs::path path = [] {
    const fs::path out = graintrace::test::process_scratch_dir() / "lammps150.h5";
    const Result r = run("gt-lammps -i " + frictionless() + " -o " + out.string() + common(0.6) + " --set ranks=2");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }();
  return path;
}

struct Worst {
  double p = 0, q = 0, z = 0;
  std::size_t rows = 0;
};
/// Largest relative differences of b against a over the rows of the first 2000 steps.
Worst compare(const Series& a, const Series& b) {
  Worst w;
  for (std::size_t k = 0; k < a.step.size() && k < b.step.size(); ++k) {
    EXPECT_EQ(a.step[k], b.step[k]) << "row " << k;
    if (a.step[k] - a.step.front() > 2000) break;
    w.p = std::max(w.p, std::abs(b.p[k] - a.p[k]) / a.p[k]);
    w.q = std::max(w.q, std::abs(b.q[k] - a.q[k]) / a.p[k]);
    w.z = std::max(w.z, std::abs(b.z[k] - a.z[k]) / a.z[k]);
    ++w.rows;
  }
  return w;
}

}  // namespace

TEST(Lammps, FrictionlessAgreesWithTriaxToOneInAMillionOverTheFirst2000Steps) {
  SKIP_WITHOUT_LAMMPS();
  const Result triax = run("gt-triax -i " + frictionless() + " -o triax.h5" + common(0.0) + k_triax_only);
  ASSERT_EQ(triax.exit_code, 0) << triax.err;
  const Result lammps = run("gt-lammps -i " + frictionless() + " -o lammps.h5" + common(0.0) + " --set ranks=1");
  ASSERT_EQ(lammps.exit_code, 0) << lammps.err;
  const Series a = read_series(work_dir() / "triax.h5");
  const Series b = read_series(work_dir() / "lammps.h5");
  ASSERT_EQ(a.step.size(), b.step.size());
  const Worst w = compare(a, b);
  EXPECT_EQ(w.rows, 21u);  // steps 0, 100, ..., 2000
  EXPECT_LT(w.p, 1e-6);
  EXPECT_LT(w.q, 1e-6);
  EXPECT_LT(w.z, 1e-6);
  // The loading moved the packing: the comparison is not of two copies of the input.
  EXPECT_GT(std::abs(a.p[20] - a.p[0]), 0.1 * a.p[0]);
  std::cout << "friction 0, first 2000 steps: max |dp|/p " << w.p << ", |dq|/p " << w.q << ", |dZ|/Z " << w.z << "\n";
}

TEST(Lammps, WithFrictionAgreesWithTriaxOnlyToTheMeasuredTolerance) {
  SKIP_WITHOUT_LAMMPS();
  const Result triax = run("gt-triax -i " + frictionless() + " -o triax.h5" + common(0.6) + k_triax_only);
  ASSERT_EQ(triax.exit_code, 0) << triax.err;
  ASSERT_TRUE(fs::exists(lammps_file()));
  const Series a = read_series(work_dir() / "triax.h5");
  const Series b = read_series(lammps_file());
  ASSERT_EQ(a.step.size(), b.step.size());
  const Worst w = compare(a, b);
  EXPECT_EQ(w.rows, 21u);
  EXPECT_LT(std::abs(b.p[1] - a.p[1]) / a.p[1], 1e-5);  // step 100
  EXPECT_LT(w.p, 3e-3);
  EXPECT_LT(w.q, 1e-2);
  EXPECT_LT(w.z, 4e-2);
  EXPECT_GT(std::abs(a.q[20]), 0.3 * a.p[20]);  // friction carried a deviator
  std::cout << "friction 0.6, first 2000 steps: max |dp|/p " << w.p << ", |dq|/p " << w.q << ", |dZ|/Z " << w.z << "\n";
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
    std::ifstream html(work_dir() / "report" / "index.html");
    std::stringstream text;
    text << html.rdbuf();
    EXPECT_NE(text.str().find("Loading run by LAMMPS"), std::string::npos);  // the report says what made the file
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
  const Result r = run("gt-lammps -i " + frictionless() + " -o never.h5" + common(0.6) + " --set lammps=" + wrapper.string());
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("ERROR: Invalid command-line argument"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work_dir() / "never.h5"));
}
