// Runs a built program (GT_BIN_DIR) in the current test's scratch folder without a shell
// quirk: exit code, whether a signal killed it, and its standard error.
#pragma once
#include <graintrace_test/scratch.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace robustness {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;  ///< exit status, or -1 when a signal ended it
  int signal = 0;      ///< the signal that ended it (0: none)
  std::string err;     ///< standard error
};

inline const fs::path& dir() { return graintrace::test::scratch_dir(); }

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// Runs "PROGRAM ARGS" (shell words) in dir().
inline Result run(const std::string& args) {
  const auto err = dir() / "stderr.txt";
  const std::string command = "cd '" + dir().string() + "' && exec " + GT_BIN_DIR + "/" + args + " 2> '" + err.string() +
                              "' > /dev/null";
  const int status = std::system(command.c_str());
  Result r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  // The shell reports a child killed by signal N as exit 128 + N.
  if (r.exit_code > 128 && r.exit_code < 160) r.signal = r.exit_code - 128;
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.err = read_text(err);
  return r;
}

inline long lines(const std::string& text) { return static_cast<long>(std::count(text.begin(), text.end(), '\n')); }

}  // namespace robustness
