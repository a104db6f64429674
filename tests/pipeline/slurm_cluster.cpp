// The tests' SLURM cluster (see slurm_cluster.hpp).
#include "slurm_cluster.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "driver_harness.hpp"

namespace graintrace::pipeline::test {

namespace {

std::string last_line(const std::string& text) {
  std::istringstream lines(text);
  std::string line, last;
  while (std::getline(lines, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

SlurmCluster::SlurmCluster(std::filesystem::path dir) : dir_(std::move(dir)) {
  // Output to a file, not a pipe: the daemons it leaves running would hold a pipe open.
  std::filesystem::create_directories(dir_);
  const auto output = dir_ / "start-slurm.out";
  const pid_t pid = start_program(".", {"bash", std::string(GT_SLURM_SCRIPTS) + "/start-slurm.sh", dir_.string()}, output);
  const int code = wait_exit(pid, 90000);
  if (code != 0) {
    std::ifstream in(output);
    std::stringstream text;
    text << in.rdbuf();
    why_not_ = last_line(text.str());
    if (why_not_.empty()) why_not_ = "start-slurm.sh exited " + std::to_string(code);
    return;
  }
  setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
  up_ = true;
}

SlurmCluster::~SlurmCluster() {
  [[maybe_unused]] const auto stopped =
      run_program(".", {"bash", std::string(GT_SLURM_SCRIPTS) + "/stop-slurm.sh", dir_.string()});
  unsetenv("SLURM_CONF");
}

std::string SlurmCluster::queue() const {
  return run_program(".", {"squeue", "--noheader", "--array", "--format=%i %T"}).output;
}

bool slurm_required() {
  const char* required = std::getenv("GT_REQUIRE_SLURM");
  return required != nullptr && std::string(required) == "1";
}

}  // namespace graintrace::pipeline::test
