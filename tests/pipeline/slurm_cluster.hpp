// A throw-away single-node SLURM cluster for the slurm executor's tests, started by
// tests/pipeline/slurm/start-slurm.sh in a folder of its own and stopped (stop-slurm.sh)
// when the object goes. Where it cannot be started the tests skip, saying why, unless
// GT_REQUIRE_SLURM=1 (CI sets it), where that is a failure.
#pragma once
#include <filesystem>
#include <string>

namespace graintrace::pipeline::test {

class SlurmCluster {
 public:
  /// Starts the cluster in `dir`; on success sets SLURM_CONF in this process (the driver
  /// and its sbatch inherit it).
  explicit SlurmCluster(std::filesystem::path dir);
  ~SlurmCluster();
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;
  [[nodiscard]] bool up() const { return up_; }
  /// Why it did not start (the script's one line), when !up().
  [[nodiscard]] const std::string& why_not() const { return why_not_; }
  /// The job ids squeue lists (any state it still shows), one per line.
  [[nodiscard]] std::string queue() const;

 private:
  std::filesystem::path dir_;
  bool up_ = false;
  std::string why_not_;
};

/// GT_REQUIRE_SLURM=1: a cluster that does not start fails the test instead of skipping it.
[[nodiscard]] bool slurm_required();

}  // namespace graintrace::pipeline::test

/// Starts a cluster in `dir` for the current test or skips (fails with GT_REQUIRE_SLURM=1).
#define GT_START_SLURM_OR_SKIP(cluster, dir)                                                          \
  ::graintrace::pipeline::test::SlurmCluster cluster(dir);                                             \
  if (!cluster.up()) {                                                                                 \
    if (::graintrace::pipeline::test::slurm_required()) FAIL() << "SLURM did not start: " << cluster.why_not(); \
    GTEST_SKIP() << "SLURM cannot be started here, so the slurm executor is not tested: " << cluster.why_not(); \
  }
