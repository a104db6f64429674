// Bad input to gt-pack and gt-inspect: each case gives a one-line error naming the file and
// the key or dataset, exit code 2, and the output that was there before is left untouched.
#include <gtest/gtest.h>
#include <graintrace_test/scratch.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graintrace/core/sha256.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int exit_code;
  std::string err;
};

const fs::path& work_dir() { return graintrace::test::scratch_dir(); }

Result run(const std::string& args) {
  const auto err = work_dir() / "stderr.txt";
  const std::string command = "cd " + work_dir().string() + " && " + GT_BIN_DIR + "/" + args + " 2> " + err.string() + " > /dev/null";
  const int status = std::system(command.c_str());
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

void write(const std::string& name, const std::string& text) { std::ofstream(work_dir() / name, std::ios::binary) << text; }

// Runs gt-pack on an existing output and checks the error and that the output is unchanged.
void expect_refused(const std::string& args, const std::vector<std::string>& needles) {
  const auto output = work_dir() / "existing.h5";
  if (!fs::exists(output)) {
    ASSERT_EQ(run("gt-pack --set count=50 -o existing.h5").exit_code, 0);
  }
  const auto before = graintrace::sha256_file(output);
  const Result r = run(args + " -o existing.h5");
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "expected one line:\n" << r.err;
  for (const auto& needle : needles) EXPECT_NE(r.err.find(needle), std::string::npos) << needle << " not in: " << r.err;
  EXPECT_EQ(graintrace::sha256_file(output), before) << "output changed by a refused run";
}

}  // namespace

TEST(BadInput, MalformedYaml) {
  write("malformed.yaml", "count: [1, 2\n");
  expect_refused("gt-pack --log-level error --params malformed.yaml", {"malformed.yaml:", "YAML"});
}
TEST(BadInput, BinaryParams) {
  write("binary.yaml", std::string("\x7f" "ELF\0\0\1", 7));
  expect_refused("gt-pack --log-level error --params binary.yaml", {"binary.yaml", "binary"});
}
TEST(BadInput, UnknownKey) {
  write("unknown.yaml", "count: 10\nsold_fraction: 0.3\n");
  expect_refused("gt-pack --log-level error --params unknown.yaml", {"unknown.yaml:2:1", "sold_fraction"});
}
TEST(BadInput, WrongType) {
  write("type.yaml", "count: many\n");
  expect_refused("gt-pack --log-level error --params type.yaml", {"type.yaml:1:8", "count", "integer"});
}
TEST(BadInput, NanIsRefused) {
  write("nan.yaml", "solid_fraction: .nan\n");
  expect_refused("gt-pack --log-level error --params nan.yaml", {"nan.yaml", "solid_fraction", "finite"});
}
TEST(BadInput, NegativeOrZeroSizes) {
  write("zero.yaml", "count: 0\n");
  expect_refused("gt-pack --log-level error --params zero.yaml", {"zero.yaml", "count", "positive"});
  write("negative.yaml", "diameter_min: -1.0e-4\n");
  expect_refused("gt-pack --log-level error --params negative.yaml", {"negative.yaml", "diameter_min", "positive"});
}
TEST(BadInput, MinAboveMax) {
  write("minmax.yaml", "diameter_min: 3.0e-4\n");
  expect_refused("gt-pack --log-level error --params minmax.yaml", {"minmax.yaml", "diameter_min", "diameter_max"});
}
TEST(BadInput, MedianOutsideRange) {
  write("median.yaml", "diameter_median: 5.0e-4\n");
  expect_refused("gt-pack --log-level error --params median.yaml", {"median.yaml", "diameter_median", "outside"});
}
TEST(BadInput, UnreachableSolidFraction) {
  write("dense.yaml", "solid_fraction: 0.62\n");
  expect_refused("gt-pack --log-level error --params dense.yaml", {"dense.yaml", "solid_fraction", "random placement"});
}
TEST(BadInput, MissingInputFile) {
  expect_refused("gt-pack --log-level error -i nowhere.csv", {"nowhere.csv", "does not exist"});
}
TEST(BadInput, OverrideOfUnknownKey) {
  expect_refused("gt-pack --log-level error --set colour=red", {"--set colour=red", "unknown key"});
}

TEST(BadInput, InspectRefusesOtherVersionAndTruncatedFiles) {
  ASSERT_EQ(run("gt-pack --log-level error --set count=30 -o small.h5").exit_code, 0);
  const Result ok = run("gt-inspect small.h5");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  // Truncate a copy to half its size.
  const auto size = fs::file_size(work_dir() / "small.h5");
  fs::copy_file(work_dir() / "small.h5", work_dir() / "cut.h5", fs::copy_options::overwrite_existing);
  fs::resize_file(work_dir() / "cut.h5", size / 2);
  const Result cut = run("gt-inspect cut.h5");
  EXPECT_EQ(cut.exit_code, 2);
  EXPECT_NE(cut.err.find("cut.h5"), std::string::npos) << cut.err;
  // A text file posing as HDF5.
  write("fake.h5", "hello\n");
  const Result fake = run("gt-inspect fake.h5");
  EXPECT_EQ(fake.exit_code, 2);
  EXPECT_NE(fake.err.find("fake.h5: not a readable HDF5 file"), std::string::npos) << fake.err;
}

TEST(GoodInput, SameSeedSameParticlesThroughTheProgram) {
  ASSERT_EQ(run("gt-pack --log-level error --set count=400 -o a.h5").exit_code, 0);
  ASSERT_EQ(run("gt-pack --log-level error --set count=400 -o b.h5").exit_code, 0);
  ASSERT_EQ(run("gt-pack --log-level error --set count=400 --set seed=9 -o c.h5").exit_code, 0);
  auto dump = [](const std::string& name) {
    const auto out = work_dir() / (name + ".txt");
    const std::string command = "h5dump -d /particles/all/position -d /particles/all/radius " +
                                (work_dir() / name).string() + " > " + out.string() + " 2>&1";
    if (std::system(command.c_str()) != 0) return std::string("h5dump failed");
    std::ifstream in(out);
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    return s.substr(s.find('\n'));  // drop the line naming the file
  };
  EXPECT_EQ(dump("a.h5"), dump("b.h5"));
  EXPECT_NE(dump("a.h5"), dump("c.h5"));
}

TEST(GoodInput, CsvSceneAndLammpsRoundTripThroughThePrograms) {
  write("pair.csv", "x,y,z,radius,vx\n0.4e-3,1e-3,1e-3,1e-4,0.1\n0.7e-3,1e-3,1e-3,1e-4,-0.1\n");
  const Result csv = run("gt-pack --log-level error -i pair.csv --set 'cell=[2.0e-3, 2.0e-3, 2.0e-3]' -o pair.h5");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  ASSERT_EQ(run("gt-inspect pair.h5 --export-lammps pair.data").exit_code, 0);
  const Result back = run("gt-pack --log-level error -i pair.data -o pair2.h5");
  ASSERT_EQ(back.exit_code, 0) << back.err;
  const Result inspect = run("gt-inspect pair2.h5");
  EXPECT_EQ(inspect.exit_code, 0) << inspect.err;
}

// Every stage program waits passively at OpenMP barriers unless told otherwise (libs/core
// app.cpp: spinning threads on a shared machine made 2 threads 7x slower than 1), after a
// short spin of 2000 rounds: started without OMP_WAIT_POLICY it runs with passive and
// GOMP_SPINCOUNT=2000, a spin count the user set is kept, and so is a policy the user set
// (with no spin count added).
TEST(GoodInput, StagesWaitPassivelyAtOpenMpBarriersUnlessToldOtherwise) {
  auto policy = [](const std::string& environment) {
    const auto err = work_dir() / "policy.txt";
    const std::string command = "cd " + work_dir().string() + " && " + environment + " " + GT_BIN_DIR +
                                "/gt-pack --log-level debug --set count=20 -o policy.h5 2> " + err.string() + " > /dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream in(err);
    std::stringstream text;
    text << in.rdbuf();
    fs::remove(work_dir() / "policy.h5");
    return text.str();
  };
  const std::string unset = policy("env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT");
  EXPECT_NE(unset.find("OMP_WAIT_POLICY=passive, GOMP_SPINCOUNT=2000"), std::string::npos) << unset;
  const std::string spin = policy("env -u OMP_WAIT_POLICY GOMP_SPINCOUNT=0");
  EXPECT_NE(spin.find("OMP_WAIT_POLICY=passive, GOMP_SPINCOUNT=0"), std::string::npos) << spin;
  const std::string active = policy("env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=active");
  EXPECT_NE(active.find("OMP_WAIT_POLICY=active, GOMP_SPINCOUNT=(unset)"), std::string::npos) << active;
}
