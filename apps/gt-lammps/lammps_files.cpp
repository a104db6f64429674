// LAMMPS files and processes for gt-lammps (lammps_files.hpp).
#include "lammps_files.hpp"

#include <graintrace/core/error.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace graintrace::lammps {

namespace fs = std::filesystem;

std::optional<fs::path> find_program(const std::string& program) {
  if (program.empty()) return std::nullopt;
  auto executable = [](const fs::path& p) { return ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p); };
  if (program.find('/') != std::string::npos) {
    if (executable(program)) return fs::path(program);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / program;
    if (executable(candidate)) return candidate;
  }
  return std::nullopt;
}

int run_program(const std::vector<std::string>& argv, const fs::path& directory, const fs::path& log) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw io_failure(std::string("cannot start ") + argv.front() + ": fork: " + std::strerror(errno));
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    if (::chdir(directory.c_str()) != 0) ::_exit(126);
    ::execv(args.front(), args.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw io_failure(std::string("waiting for ") + argv.front() + ": " + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

std::string first_error_line(const std::vector<fs::path>& files) {
  for (const auto& f : files) {
    std::ifstream in(f);
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("ERROR", 0) == 0) return line;
  }
  return "";
}

std::size_t DumpFrame::column(const std::string& name, const fs::path& file) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return k;
  throw io_failure(file.string() + ": step " + std::to_string(step) + ": column " + name + " is missing");
}

std::vector<DumpFrame> read_dump(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw io_failure(file.string() + ": cannot open the LAMMPS dump");
  std::vector<DumpFrame> frames;
  std::string line;
  std::size_t line_number = 0;
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) throw io_failure(file.string() + ": line " + std::to_string(line_number) + ": expected " + what);
    ++line_number;
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0)
      throw io_failure(file.string() + ": line " + std::to_string(line_number) + ": expected ITEM: TIMESTEP");
    DumpFrame f;
    next("the step");
    f.step = std::stoll(line);
    next("ITEM: NUMBER OF");
    next("the count");
    const std::size_t count = std::stoull(line);
    next("ITEM: BOX BOUNDS");
    for (int a = 0; a < 3; ++a) {
      next("box bounds");
      std::istringstream s(line);
      s >> f.lo[static_cast<std::size_t>(a)] >> f.hi[static_cast<std::size_t>(a)];
    }
    next("ITEM: ATOMS or ENTRIES");
    {
      std::istringstream s(line);
      std::string word;
      s >> word >> word;  // "ITEM:" "ATOMS"/"ENTRIES"
      while (s >> word) f.columns.push_back(word);
    }
    f.rows.reserve(count);
    for (std::size_t r = 0; r < count; ++r) {
      next("a data row");
      std::vector<double> row;
      row.reserve(f.columns.size());
      const char* p = line.c_str();
      char* end = nullptr;
      for (std::size_t c = 0; c < f.columns.size(); ++c) {
        const double v = std::strtod(p, &end);
        if (end == p)
          throw io_failure(file.string() + ": line " + std::to_string(line_number) + ": expected " +
                           std::to_string(f.columns.size()) + " numbers");
        row.push_back(v);
        p = end;
      }
      f.rows.push_back(std::move(row));
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

std::size_t Thermo::column(const std::string& name, const fs::path& file) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return k;
  throw io_failure(file.string() + ": thermo column " + name + " is missing");
}

Thermo read_thermo(const fs::path& log, const std::string& first_column) {
  std::ifstream in(log);
  if (!in) throw io_failure(log.string() + ": cannot open the LAMMPS log");
  Thermo t;
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string first;
    s >> first;
    if (!inside) {
      if (first == first_column) {
        t.columns.push_back(first);
        std::string word;
        while (s >> word) t.columns.push_back(word);
        inside = true;
      }
      continue;
    }
    if (line.rfind("Loop time", 0) == 0) return t;
    std::vector<double> row;
    const char* p = line.c_str();
    char* end = nullptr;
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const double v = std::strtod(p, &end);
      if (end == p) break;
      row.push_back(v);
      p = end;
    }
    if (row.size() == t.columns.size()) t.rows.push_back(std::move(row));  // warnings between rows are skipped
  }
  if (!inside) throw io_failure(log.string() + ": no thermo output (no line starting with " + first_column + ")");
  return t;
}

}  // namespace graintrace::lammps
