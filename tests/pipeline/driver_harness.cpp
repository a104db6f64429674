// Test harness for the driver's end-to-end tests (see driver_harness.hpp).
#include "driver_harness.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace graintrace::pipeline::test {

namespace {

/// Runs `command` (argv[0] looked up on PATH) in `dir` with stdout and stderr on `output_fd`.
[[noreturn]] void exec_in(const std::filesystem::path& dir, const std::vector<std::string>& command, int output_fd) {
  if (chdir(dir.c_str()) != 0) _exit(126);
  dup2(output_fd, STDOUT_FILENO);
  dup2(output_fd, STDERR_FILENO);
  std::vector<char*> argv;
  for (const auto& arg : command) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  execvp(argv[0], argv.data());
  _exit(127);
}

[[noreturn]] void exec_driver(const std::filesystem::path& dir, const std::vector<std::string>& args, int output_fd) {
  std::vector<std::string> command{bin_program("gt-run").string()};
  command.insert(command.end(), args.begin(), args.end());
  exec_in(dir, command, output_fd);
}

DriverResult run_with(const std::filesystem::path& dir, const std::vector<std::string>& command) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    exec_in(dir, command, fds[1]);
  }
  close(fds[1]);
  DriverResult result;
  char buffer[4096];
  ssize_t got = 0;
  while ((got = read(fds[0], buffer, sizeof buffer)) > 0) result.output.append(buffer, static_cast<std::size_t>(got));
  close(fds[0]);
  result.exit_code = wait_exit(pid);
  return result;
}

}  // namespace

Sandbox::Sandbox() {
  std::string pattern = (std::filesystem::temp_directory_path() / "gt-run-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  dir_ = pattern;
}

Sandbox::~Sandbox() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void Sandbox::write(const std::string& name, const std::string& text) const {
  std::filesystem::create_directories(path(name).parent_path());
  std::ofstream(path(name), std::ios::binary) << text;
}

std::string Sandbox::read(const std::string& name) const {
  std::ifstream in(path(name), std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

DriverResult run_driver(const std::filesystem::path& dir, const std::vector<std::string>& args) {
  std::vector<std::string> command{bin_program("gt-run").string()};
  command.insert(command.end(), args.begin(), args.end());
  return run_with(dir, command);
}

DriverResult run_program(const std::filesystem::path& dir, const std::vector<std::string>& command) {
  return run_with(dir, command);
}

pid_t start_program(const std::filesystem::path& dir, const std::vector<std::string>& command,
                    const std::filesystem::path& output_file) {
  const int fd = open(output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + output_file.string());
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);  // its own process group, as a shell's foreground job: Ctrl-C reaches all of it
    exec_in(dir, command, fd);
  }
  setpgid(pid, pid);
  close(fd);
  return pid;
}

pid_t start_driver(const std::filesystem::path& dir, const std::vector<std::string>& args,
                   const std::filesystem::path& output_file) {
  const int fd = open(output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + output_file.string());
  const pid_t pid = fork();
  if (pid == 0) exec_driver(dir, args, fd);
  close(fd);
  return pid;
}

int wait_exit(pid_t pid, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    int status = 0;
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (done < 0 || std::chrono::steady_clock::now() > deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool wait_for_file(const std::filesystem::path& path, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!std::filesystem::exists(path)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::set<std::string> ran_stages(const std::string& output) {
  std::set<std::string> names;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind("run ", 0) == 0) names.insert(line.substr(4, line.find(" (") - 4));
  return names;
}

std::string line_with(const std::string& output, const std::string& fragment) {
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line))
    if (line.find(fragment) != std::string::npos) return line;
  return "";
}

Marker read_marker(const std::filesystem::path& path) {
  Marker marker;
  // The marker may be seen before its one line is complete: retry briefly.
  for (int attempt = 0; attempt < 200 && marker.time_ns == 0; ++attempt) {
    std::ifstream in(path);
    in >> marker.pid >> marker.time_ns;
    if (marker.time_ns == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return marker;
}

std::filesystem::path bin_program(const std::string& name) { return std::filesystem::path(GT_BIN_DIR) / name; }

}  // namespace graintrace::pipeline::test
