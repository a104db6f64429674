// Runs one of the built programs (GT_BIN_DIR) in a per-process scratch folder and returns its
// exit code and standard error.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <graintrace_test/scratch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace graintrace::fixture {

struct ProgramResult {
  int exit_code = -1;
  std::string err;
};

/// This test's own scratch folder (tests/support/graintrace_test/scratch.hpp).
inline const std::filesystem::path& scratch_dir() { return graintrace::test::scratch_dir(); }

inline std::filesystem::path scratch(const std::string& name) { return scratch_dir() / name; }

/// Runs "GT_BIN_DIR/<args>" in the scratch folder.
inline ProgramResult run_program(const std::string& args) {
  const auto err = scratch_dir() / "stderr.txt";
  const std::string command = "cd " + scratch_dir().string() + " && " + GT_BIN_DIR + "/" + args +
                              " --log-level error 2> " + err.string() + " > /dev/null";
  const int status = std::system(command.c_str());
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

}  // namespace graintrace::fixture
