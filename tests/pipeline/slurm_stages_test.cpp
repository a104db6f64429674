// gt-run --executor slurm with the real stages on a real single-node SLURM
// (slurm_cluster.hpp): the quickstart manifest (pipelines/quickstart.yaml) and a 4-branch
// sweep on the stage tests' tiny scene (triax and its XDMF as job arrays) run, each at the same
// time as the local executor on the same manifest, to the same outputs as it: every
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

/// The names in `a` that are not in `b`.
std::string missing_from(const std::set<std::string>& a, const std::set<std::string>& b) {
  std::string names;
  for (const auto& name : a)
    if (!b.count(name)) names += " " + name;
  return names;
}

/// Runs `manifest` locally into local-NAME/ and, at the same time, through SLURM into
/// slurm-NAME/ (the two share the machine's cores), and compares them.
void expect_same_as_local(const Sandbox& box, const std::string& name) {
  const std::string manifest = name + ".yaml", local_dir = "local-" + name, slurm_dir = "slurm-" + name;
  const auto log = box.path(name + ".slurm.out");
  const pid_t slurm = start_driver(box.dir(), {manifest, "--run-dir", slurm_dir, "--executor", "slurm", "--poll-interval", "1"},
                                   log);
  const auto local = run_driver(box.dir(), {manifest, "--run-dir", local_dir, "-j", "2"});
  const int slurm_code = wait_exit(slurm, 1'200'000);
  ASSERT_EQ(local.exit_code, 0) << local.output;
  ASSERT_EQ(slurm_code, 0) << box.read(name + ".slurm.out");
  const auto files = stage_files(box.path(local_dir));
  const auto slurm_files = stage_files(box.path(slurm_dir));
  EXPECT_EQ(slurm_files, files) << "only local:" << missing_from(files, slurm_files)
                                << "\nonly slurm:" << missing_from(slurm_files, files);
  int compared = 0;
  for (const auto& file : files) {
    const std::string extension = std::filesystem::path(file).extension().string();
    if (extension == ".h5") {
      const auto diff = run_program(box.dir(), {"h5diff", "--exclude-path", "/provenance", local_dir + "/" + file,
                                                slurm_dir + "/" + file});
      EXPECT_EQ(diff.exit_code, 0) << file << ":\n" << diff.output;
      ++compared;
    } else if (extension == ".xdmf") {
      EXPECT_EQ(box.read(local_dir + "/" + file), box.read(slurm_dir + "/" + file)) << file;
      ++compared;
    }
  }
  EXPECT_GT(compared, 3) << "nothing compared";
  const auto again = run_driver(box.dir(), {manifest, "--run-dir", slurm_dir, "--executor", "slurm", "--poll-interval", "1"});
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
    expect_same_as_local(box, "sweep");
    const auto submitted = box.read("sweep.slurm.out");
    EXPECT_FALSE(line_with(submitted, "--array=0,1,2,3").empty()) << submitted;
    EXPECT_FALSE(line_with(submitted, "--array=0,1,2,3 --dependency=aftercorr:").empty()) << submitted;
  }
  {
    SCOPED_TRACE("quickstart");
    expect_same_as_local(box, "quickstart");
  }
}

}  // namespace
}  // namespace graintrace::pipeline::test
