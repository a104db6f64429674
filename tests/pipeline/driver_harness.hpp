// Test harness for the driver's end-to-end tests: a throw-away working folder, running the
// real gt-run (fork/exec, in that folder) in the foreground or background, and reading what
// it printed and wrote.
#pragma once
#include <sys/types.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace graintrace::pipeline::test {

/// A temporary working folder, removed with everything in it when the test ends.
class Sandbox {
 public:
  Sandbox();
  ~Sandbox();
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  /// Path of `name` inside the sandbox.
  [[nodiscard]] std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  /// Writes `text` (bytes as given) to `name`.
  void write(const std::string& name, const std::string& text) const;
  /// Content of `name` ("" when missing).
  [[nodiscard]] std::string read(const std::string& name) const;

 private:
  std::filesystem::path dir_;
};

/// How a driver run ended and what it printed (stdout and stderr together).
struct DriverResult {
  int exit_code = -1;   ///< exit status, or 128 + signal
  std::string output;   ///< everything printed
};

/// Runs `gt-run args...` in `dir` and waits for it.
[[nodiscard]] DriverResult run_driver(const std::filesystem::path& dir, const std::vector<std::string>& args);

/// Runs `command` (argv[0] looked up on PATH, e.g. make) in `dir` and waits for it.
[[nodiscard]] DriverResult run_program(const std::filesystem::path& dir, const std::vector<std::string>& command);

/// Starts `command` in `dir`, in a process group of its own (its pid), output to `output_file`.
[[nodiscard]] pid_t start_program(const std::filesystem::path& dir, const std::vector<std::string>& command,
                                  const std::filesystem::path& output_file);

/// Starts `gt-run args...` in `dir` with its output going to `output_file`; returns its pid.
[[nodiscard]] pid_t start_driver(const std::filesystem::path& dir, const std::vector<std::string>& args,
                                 const std::filesystem::path& output_file);

/// Waits for child `pid` up to `timeout_ms`; returns its exit status (128 + signal when
/// killed), or -1 on timeout.
[[nodiscard]] int wait_exit(pid_t pid, int timeout_ms = 20000);

/// Waits up to `timeout_ms` for `path` to exist.
[[nodiscard]] bool wait_for_file(const std::filesystem::path& path, int timeout_ms = 10000);

/// The stages a driver output says it started ("run NAME (...)" lines).
[[nodiscard]] std::set<std::string> ran_stages(const std::string& output);

/// The line of `output` containing `fragment` ("" when none).
[[nodiscard]] std::string line_with(const std::string& output, const std::string& fragment);

/// The (pid, monotonic ns) recorded in a gt-fake-stage marker file.
struct Marker {
  pid_t pid = 0;        ///< the stage process
  long long time_ns = 0;  ///< steady clock time
};
[[nodiscard]] Marker read_marker(const std::filesystem::path& path);

/// Path of a program built into the same bin/ as gt-run.
[[nodiscard]] std::filesystem::path bin_program(const std::string& name);

}  // namespace graintrace::pipeline::test
