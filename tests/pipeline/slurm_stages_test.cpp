// gt-run --executor slurm with the real stages on a real single-node SLURM
// (slurm_cluster.hpp): the quickstart manifest (pipelines/quickstart.yaml) and a 4-branch
// sweep on the stage tests' tiny scene run to the same outputs as the local executor: every
// HDF5 file equal under h5diff with /provenance aside (host, times, command line and
// fingerprint vary by run; the same comparison as the Makefile test), the XDMF files byte for
// byte, and the same files in every stage folder. A second slurm run submits nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "driver_harness.hpp"
#include "slurm_cluster.hpp"

namespace graintrace::pipeline::test {
namespace {

/// Every file under `run` but the driver's own (its dot files, lock and job record), relative.
std::set<std::string> stage_files(const std::filesystem::path& run) {
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(run)) {
    const auto relative = entry.path().lexically_relative(run).string();
    if (!entry.is_regular_file() || relative.front() == '.' || relative.find("/.") != std::string::npos) continue;
    if (relative == "gt-run.lock" || relative == "gt-run.jobs") continue;
    files.insert(relative);
  }
  return files;
}

/// Runs `manifest` locally into local/ and through SLURM into slurm/ and compares them.
void expect_same_as_local(const Sandbox& box, const std::string& manifest) {
  const auto local = run_driver(box.dir(), {manifest, "--run-dir", "local", "-j", "2"});
  ASSERT_EQ(local.exit_code, 0) << local.output;
  const auto slurm = run_driver(box.dir(), {manifest, "--run-dir", "slurm", "--executor", "slurm", "--poll-interval", "1"});
  ASSERT_EQ(slurm.exit_code, 0) << slurm.output;
  const auto files = stage_files(box.path("local"));
  EXPECT_EQ(stage_files(box.path("slurm")), files);
  int compared = 0;
  for (const auto& name : files) {
    const std::string extension = std::filesystem::path(name).extension().string();
    if (extension == ".h5") {
      const auto diff = run_program(box.dir(), {"h5diff", "--exclude-path", "/provenance", "local/" + name, "slurm/" + name});
      EXPECT_EQ(diff.exit_code, 0) << name << ":\n" << diff.output;
      ++compared;
    } else if (extension == ".xdmf") {
      EXPECT_EQ(box.read("local/" + name), box.read("slurm/" + name)) << name;
      ++compared;
    }
  }
  EXPECT_GT(compared, 3) << "nothing compared";
  const auto again = run_driver(box.dir(), {manifest, "--run-dir", "slurm", "--executor", "slurm", "--poll-interval", "1"});
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(line_with(again.output, "submitted ").empty()) << again.output;
}

TEST(SlurmStages, QuickstartAndSweepEqualLocalExecutor) {
  setenv("OMP_NUM_THREADS", "1", 1);  // the stages and their jobs inherit it: same threads, cheap
  Sandbox box;
  GT_START_SLURM_OR_SKIP(cluster, box.path("cluster"));
  std::filesystem::copy_file(std::filesystem::path(GT_SOURCE_DIR) / "pipelines/quickstart.yaml", box.path("quickstart.yaml"));
  box.write("sweep.yaml", "pipeline: tiny-sweep\nrun_dir: run\nstages:\n"
                          "  pack:\n    program: gt-pack\n    outputs: [packing.h5]\n"
                          "    params: {count: 150, solid_fraction: 0.45}\n"
                          "  compact:\n    program: gt-compact\n    inputs: [pack]\n    outputs: [compacted.h5]\n"
                          "  triax:\n    program: gt-triax\n    inputs: [compact]\n    outputs: [triax.h5]\n"
                          "    params: {final_strain: 0.0005, snapshot_strains: [0.0], contact_override: true}\n"
                          "    sweep: {friction: [0.3, 0.4, 0.5, 0.6]}\n"
                          "  paraview:\n    program: gt-xdmf\n    inputs: [triax]\n    outputs: [triax.xdmf]\n");
  {
    SCOPED_TRACE("4-branch sweep");
    expect_same_as_local(box, "sweep.yaml");
  }
  {
    SCOPED_TRACE("quickstart");
    expect_same_as_local(box, "quickstart.yaml");
  }
}

}  // namespace
}  // namespace graintrace::pipeline::test
