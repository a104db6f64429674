// What the stage tests share: a scratch folder per test process, running a program from the
// build's bin/ in it (exit code and stderr), and a compacted 150-sphere state made once.
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace stage_tests {

namespace fs = std::filesystem;

inline const fs::path& work_dir() {
  static const fs::path dir = [] {
    const auto d = fs::temp_directory_path() / ("gt_stages_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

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

/// A compacted 150-sphere state in work_dir(), made once per process.
inline const std::string& compacted() {
  static const std::string name = [] {
    EXPECT_EQ(run("gt-pack --set count=150 --set solid_fraction=0.45 -o p150.h5").exit_code, 0);
    const Result r = run("gt-compact -i p150.h5 -o c150.h5 --threads 1");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return std::string("c150.h5");
  }();
  return name;
}

}  // namespace stage_tests
