// Child processes, program lookup and command-line quoting (see process.hpp).
#include "graintrace/pipeline/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "graintrace/core/error.hpp"

namespace graintrace::pipeline {

namespace {

/// The child side of a fork: only async-signal-safe calls until exec.
[[noreturn]] void exec_child(const std::vector<char*>& args, pid_t parent, int stdout_fd, bool with_stderr) {
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(128 + SIGTERM);  // the driver died before prctl took effect
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
  if (stdout_fd >= 0) dup2(stdout_fd, STDOUT_FILENO);
  if (stdout_fd >= 0 && with_stderr) dup2(stdout_fd, STDERR_FILENO);
  execv(args[0], args.data());
  const char* reason = strerror(errno);
  const char prefix[] = "gt-run: cannot execute ";
  [[maybe_unused]] auto ignored = write(STDERR_FILENO, prefix, sizeof prefix - 1);
  ignored = write(STDERR_FILENO, args[0], strlen(args[0]));
  ignored = write(STDERR_FILENO, ": ", 2);
  ignored = write(STDERR_FILENO, reason, strlen(reason));
  ignored = write(STDERR_FILENO, "\n", 1);
  _exit(127);
}

pid_t fork_exec(const std::vector<std::string>& argv, int stdout_fd, int close_fd, bool with_stderr = false) {
  std::vector<char*> args;
  for (const auto& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw io_failure("cannot start " + argv.front() + ": fork failed: " + std::strerror(errno));
  if (pid == 0) {
    if (close_fd >= 0) close(close_fd);
    exec_child(args, parent, stdout_fd, with_stderr);
  }
  return pid;
}

bool is_executable(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && access(path.c_str(), X_OK) == 0;
}

}  // namespace

pid_t spawn_process(const std::vector<std::string>& argv) { return fork_exec(argv, -1, -1); }

Captured run_capture(const std::vector<std::string>& argv, bool with_stderr) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw io_failure(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t pid = fork_exec(argv, fds[1], fds[0], with_stderr);
  close(fds[1]);
  Captured result;
  char buffer[4096];
  for (;;) {
    const ssize_t got = read(fds[0], buffer, sizeof buffer);
    if (got > 0) result.output.append(buffer, static_cast<std::size_t>(got));
    else if (got == 0 || errno != EINTR) break;
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = exit_code_of(status);
  return result;
}

int exit_code_of(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return 1;
}

std::filesystem::path executable_dir() { return std::filesystem::read_symlink("/proc/self/exe").parent_path(); }

std::optional<std::filesystem::path> find_program(const std::string& name, const std::filesystem::path& base_dir,
                                                  const std::filesystem::path& program_dir) {
  if (name.find('/') != std::string::npos) {
    const std::filesystem::path path = std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : base_dir / name;
    return is_executable(path) ? std::optional(path.lexically_normal()) : std::nullopt;
  }
  if (is_executable(program_dir / name)) return program_dir / name;
  const char* search = std::getenv("PATH");
  std::string rest = search ? search : "";
  while (!rest.empty()) {
    const auto colon = rest.find(':');
    const std::string dir = rest.substr(0, colon);
    rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
    const auto path = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (is_executable(path)) return std::filesystem::absolute(path).lexically_normal();
  }
  return std::nullopt;
}

std::string command_line_text(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& arg : argv) {
    const bool plain = !arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                             "0123456789_-+=./:,@%") == std::string::npos;
    std::string quoted = "'";
    for (const char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += (line.empty() ? "" : " ") + (plain ? arg : quoted + "'");
  }
  return line;
}

}  // namespace graintrace::pipeline
