// Child processes for the driver. Programs are started by fork/exec with an argv, never
// through a shell; each child gets PR_SET_PDEATHSIG(SIGTERM) so it stops when the driver
// dies, stdin from /dev/null, and the driver's stdout and stderr. Also: finding programs
// (the driver's own folder first, then PATH) and quoting a command line for a terminal.
#pragma once
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace graintrace::pipeline {

/// Starts `argv[0]` (a path) with `argv`; returns the child's pid. Throws io_failure when fork fails.
[[nodiscard]] pid_t spawn_process(const std::vector<std::string>& argv);

/// What a finished program printed and how it ended.
struct Captured {
  int exit_code = 0;   ///< exit status, or 128 + signal number when killed
  std::string output;  ///< everything it wrote to stdout
};

/// Runs `argv` to completion, capturing its stdout (and its stderr with `with_stderr`;
/// otherwise stderr is passed through).
[[nodiscard]] Captured run_capture(const std::vector<std::string>& argv, bool with_stderr = false);

/// Exit status from a waitpid status: the exit code, or 128 + signal number.
[[nodiscard]] int exit_code_of(int wait_status);

/// The folder holding the running executable (from /proc/self/exe).
[[nodiscard]] std::filesystem::path executable_dir();

/// Finds program `name`: a name with '/' is a path relative to `base_dir`; a bare name is
/// looked up in `program_dir`, then on PATH. nullopt when there is no such executable.
[[nodiscard]] std::optional<std::filesystem::path> find_program(const std::string& name,
                                                                const std::filesystem::path& base_dir,
                                                                const std::filesystem::path& program_dir);

/// `argv` as one line a POSIX shell reads back to the same argv (single quotes where needed).
[[nodiscard]] std::string command_line_text(const std::vector<std::string>& argv);

}  // namespace graintrace::pipeline
