// Issue 13, one test (or a few) per class: a full disk, outputs that must never be written
// (a device, an input, outside the run tree), bad values that used to pass --check, step
// budgets, misleading messages and leftover temporaries. The programs run as a user runs
// them, each test in its own scratch folder.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <graintrace/core/sha256.hpp>

#include <cmath>

#include "programs.hpp"

using namespace robustness;

namespace {

// A tiny tmpfs mounted in the test folder, unmounted when the test ends.
class SmallDisk {
 public:
  explicit SmallDisk(const fs::path& where, const std::string& size) : path_(where) {
    fs::create_directories(path_);
    mounted_ = ::geteuid() == 0 && ::mount("tmpfs", path_.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
  }
  [[nodiscard]] bool mounted() const { return mounted_; }

 private:
  fs::path path_;
  bool mounted_ = false;
};

std::vector<std::string> temporaries(const fs::path& folder) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path().string());
  return out;
}

void expect_one_line(const Result& r, int code, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "\n" << r.err;
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(lines(r.err), 1) << "expected one line:\n" << r.err;
  for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in: " << r.err;
}

}  // namespace

// ---- 1. Tests cannot race: a folder per test ------------------------------------------------

TEST(Scratch, EveryTestHasItsOwnEmptyFolder) {
  const auto& folder = graintrace::test::scratch_dir();
  EXPECT_NE(folder.filename().string().find("Scratch_EveryTestHasItsOwnEmptyFolder_"), std::string::npos) << folder;
  EXPECT_TRUE(fs::is_empty(folder));
  EXPECT_NE(folder, graintrace::test::process_scratch_dir());
}

// ---- 2. Full disk: exit 4 with the system's reason, previous output intact, no temporary --

TEST(FullDisk, WritersExitFourAndKeepThePreviousOutput) {
  SmallDisk disk(dir() / "full", "160k");
  if (!disk.mounted()) GTEST_SKIP() << "needs root to mount a small tmpfs (run as root to exercise a full disk)";
  ASSERT_EQ(run("gt-pack --log-level error --set count=10 -o full/out.h5").exit_code, 0);
  const std::string before = graintrace::sha256_file(dir() / "full/out.h5");
  const Result pack = run("gt-pack --log-level error --set count=20000 --set solid_fraction=0.1 -o full/out.h5");
  expect_one_line(pack, 4, {"full/", "No space left on device"});
  EXPECT_EQ(graintrace::sha256_file(dir() / "full/out.h5"), before);
  EXPECT_TRUE(temporaries(dir() / "full").empty());

  // A checkpointing stage (checkpoint every few steps) into the full disk.
  ASSERT_EQ(run("gt-pack --log-level error --set count=3000 --set solid_fraction=0.1 -o big.h5").exit_code, 0);
  const Result compact = run("gt-compact --log-level error -i big.h5 -o full/out.h5 --set mode=fixed --set steps=40 "
                             "--set check_interval=10 --set checkpoint_minutes=1e-9 --threads 1");
  expect_one_line(compact, 4, {"out.h5", "No space left on device"});
  EXPECT_EQ(graintrace::sha256_file(dir() / "full/out.h5"), before);
  EXPECT_TRUE(temporaries(dir() / "full").empty());
}

// ---- 2. A packing whose cell holds NaN: validators refuse it, nothing crashes ----------------

TEST(DamagedFile, NanCellIsRefusedByEveryReader) {
  ASSERT_EQ(run("gt-pack --log-level error --set count=40 -o nan.h5").exit_code, 0);
  {  // Damage it behind the library's back.
    const hid_t file = H5Fopen((dir() / "nan.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t edges = H5Dopen2(file, "/particles/all/box/edges", H5P_DEFAULT);
    ASSERT_GE(edges, 0);
    std::vector<double> values(9, std::nan(""));
    ASSERT_GE(H5Dwrite(edges, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    H5Dclose(edges);
    H5Fclose(file);
  }
  expect_one_line(run("gt-inspect nan.h5"), 2, {"nan.h5", "/particles/all/box/edges", "NaN"});
  expect_one_line(run("gt-compact -i nan.h5 -o never.h5"), 2, {"nan.h5", "NaN"});
  EXPECT_FALSE(fs::exists(dir() / "never.h5"));
}

// ---- 3. Files that must never be written ----------------------------------------------------

TEST(Outputs, NonRegularOutputIsRefusedAndLeftAlone) {
  ASSERT_EQ(::mkfifo((dir() / "pipe").c_str(), 0600), 0);
  expect_one_line(run("gt-pack --log-level error --set count=10 -o pipe"), 2, {"pipe", "not a regular file"});
  EXPECT_TRUE(fs::is_fifo(dir() / "pipe"));
  fs::create_directories(dir() / "folder");
  expect_one_line(run("gt-pack --log-level error --set count=10 -o folder"), 2, {"folder", "not a regular file"});
  if (::geteuid() == 0 && fs::is_character_file("/dev/null")) {
    // As root the rename would replace the device node: it must be refused.
    expect_one_line(run("gt-pack --log-level error --set count=10 -o /dev/null"), 2, {"/dev/null", "not a regular file"});
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
  }
}

TEST(Outputs, OutputThatIsAnInputIsRefused) {
  ASSERT_EQ(run("gt-pack --log-level error --set count=40 -o in.h5").exit_code, 0);
  const std::string before = graintrace::sha256_file(dir() / "in.h5");
  fs::create_symlink("in.h5", dir() / "link.h5");
  fs::create_hard_link(dir() / "in.h5", dir() / "hard.h5");
  for (const char* output : {"in.h5", "./in.h5", "link.h5", "hard.h5"})
    expect_one_line(run(std::string("gt-compact -i in.h5 -o ") + output), 2, {output, "is the input"});
  EXPECT_EQ(graintrace::sha256_file(dir() / "in.h5"), before);
}

// ---- 4. Bad values: ranges in --check, plausibility, NaN never written ------------------------

TEST(BadValues, RangesAreCheckedByCheckBeforeAnythingRuns) {
  ASSERT_EQ(run("gt-pack --log-level error --set count=40 -o p.h5").exit_code, 0);
  expect_one_line(run("gt-pack --check --set count=-1 -o x.h5"), 2, {"count", "-1"});
  expect_one_line(run("gt-compact --check -i p.h5 --set shear_modulus=0 -o x.h5"), 2, {"shear_modulus", "found 0"});
  expect_one_line(run("gt-triax --check -i p.h5 --set final_strain=2 -o x.h5"), 2, {"final_strain", "below 1"});
  expect_one_line(run("gt-triax --check -i p.h5 --set target_pressure=1e300 -o x.h5"), 2, {"target_pressure", "1e+300"});
  expect_one_line(run("gt-triax --check -i p.h5 --set inertial_number=1e300 -o x.h5"), 2, {"inertial_number"});
  expect_one_line(run("gt-triax --check -i p.h5 --set shear_modulus=1e300 -o x.h5"), 2, {"shear_modulus"});
  expect_one_line(run("gt-triax --check -i p.h5 --set inertial_number=0 -o x.h5"), 2, {"key 'inertial_number'"});
  EXPECT_FALSE(fs::exists(dir() / "x.h5"));
}

TEST(BadValues, TruncatedCsvNumberIsRefused) {
  // "1.0e-4" cut to "1.0" in the last line, which also lost its newline: a 1 m radius.
  write_text(dir() / "cut.csv", "x,y,z,radius\n0.5e-3,0.5e-3,0.5e-3,1.0e-4\n1.5e-3,1.5e-3,1.5e-3,1.0");
  expect_one_line(run("gt-pack --log-level error -i cut.csv --set 'cell=[2e-3, 2e-3, 2e-3]' -o cut.h5"), 2,
                  {"cut.csv:3", "radius", "truncated"});
  EXPECT_FALSE(fs::exists(dir() / "cut.h5"));
}

// ---- 6. Messages that name the real cause -----------------------------------------------------

TEST(Messages, InputFolderAndEmptyOverride) {
  fs::create_directories(dir() / "adir");
  expect_one_line(run("gt-compact -i adir -o x.h5"), 2, {"adir", "is a folder"});
  expect_one_line(run("gt-pack --set count= -o x.h5"), 2, {"count", "found no value"});
}

TEST(Messages, SoftMaterialAndOversizedTimeStepNameTheirKeys) {
  ASSERT_EQ(run("gt-pack --log-level error --set count=60 --set solid_fraction=0.3 -o p.h5").exit_code, 0);
  expect_one_line(run("gt-compact --log-level error -i p.h5 -o x.h5 --set shear_modulus=1e6"), 2,
                  {"shear_modulus", "too soft", "max_overlap_ratio", "target_pressure"});
  expect_one_line(run("gt-compact --log-level error -i p.h5 -o x.h5 --set time_step=1e-3"), 2,
                  {"time step", "force_time_step"});
  expect_one_line(run("gt-compact --log-level error -i p.h5 -o x.h5 --set time_step=1e-3 --set force_time_step=true"),
                  2, {"max_strain_rate", "per step"});
  expect_one_line(run("gt-compact --log-level error -i p.h5 -o x.h5 --set friction=0"), 2,
                  {"friction", "normal_damping_ratio", "local_damping", "nothing dissipates"});
  // Kuhn's viscous damping acts only on sticking contacts, and a frictionless one never sticks.
  expect_one_line(run("gt-compact --log-level error -i p.h5 -o x.h5 --set friction=0 --set normal_damping_ratio=0.03"),
                  2, {"friction", "damping_only_sticking", "nothing dissipates"});
  // A forced step 4x the Rayleigh step of the smallest sphere (3.95e-8 s): the blow-up is caught
  // (exit 3) and blamed on the step, not on the material.
  ASSERT_EQ(run("gt-pack --log-level error --set count=150 --set solid_fraction=0.35 -o p150.h5").exit_code, 0);
  expect_one_line(run("gt-compact --log-level error -i p150.h5 -o x.h5 --set time_step=1.6e-7 --set force_time_step=true"),
                  3, {"overlap", "time step", "stable limit", "key 'time_step'", "force_time_step"});
  EXPECT_FALSE(fs::exists(dir() / "x.h5"));
}

// ---- 7. Leftovers: temporaries of dead runs are cleaned by the next run ------------------------

TEST(Leftovers, StaleTemporariesOfDeadRunsAreRemoved) {
  // PID 4194304 is above Linux's largest PID: no process can have it.
  write_text(dir() / ".out.h5.tmp.4194304", "half a file");
  write_text(dir() / ".out.h5.checkpoint.tmp.4194304", "half a checkpoint");
  const std::string live = ".other.h5.tmp." + std::to_string(::getpid());  // a live writer's: kept
  write_text(dir() / live, "being written");
  ASSERT_EQ(run("gt-pack --log-level error --set count=10 -o out.h5").exit_code, 0);
  EXPECT_FALSE(fs::exists(dir() / ".out.h5.tmp.4194304"));
  EXPECT_FALSE(fs::exists(dir() / ".out.h5.checkpoint.tmp.4194304"));
  EXPECT_TRUE(fs::exists(dir() / live));
}
