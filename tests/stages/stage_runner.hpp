// What the stage tests share: a scratch folder per test process, running a program from the
// build's bin/ in it (exit code and stderr), and a compacted 150-sphere state made once.
#pragma once
#include <gtest/gtest.h>
#include <graintrace_test/scratch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace stage_tests {

namespace fs = std::filesystem;

/// This test's own scratch folder (tests/support/graintrace_test/scratch.hpp).
inline const fs::path& work_dir() { return graintrace::test::scratch_dir(); }

struct Result {
  int exit_code;
  std::string err;
};

/// Runs "PROGRAM ARGS" (a shell command line) in work_dir() with --log-level warn.
inline Result run(const std::string& args) {
  const auto err = work_dir() / "stderr.txt";
  const std::string command =
      "cd " + work_dir().string() + " && " + GT_BIN_DIR + "/" + args + " --log-level warn 2> " + err.string() + " > /dev/null";
  const int status = std::system(command.c_str());
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

/// A compacted 150-sphere state (absolute path) in the process cache folder, made once per process.
inline const std::string& compacted() {
  static const std::string name = [] {
    const auto cache = graintrace::test::process_scratch_dir();
    const std::string packing = (cache / "p150.h5").string(), state = (cache / "c150.h5").string();
    EXPECT_EQ(run("gt-pack --set count=150 --set solid_fraction=0.45 -o " + packing).exit_code, 0);
    const Result r = run("gt-compact -i " + packing + " -o " + state + " --threads 1");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return state;
  }();
  return name;
}

/// The 150-sphere packing compacted() starts from (absolute path).
inline std::string compacted_packing() {
  (void)compacted();
  return (graintrace::test::process_scratch_dir() / "p150.h5").string();
}

}  // namespace stage_tests
