// gt-run --executor slurm against a real single-node SLURM (slurm_cluster.hpp) with
// gt-fake-stage: a swept chain runs as a job array per stage to the same outputs as the
// local executor, a second run submits nothing, --status names the jobs; a failed job stops
// the run (queued jobs cancelled) and a rerun resubmits exactly what did not complete;
// SIGINT cancels the submitted jobs. And, with no SLURM at all: a missing sbatch and a bad
// `slurm:` key are one-line errors with exit code 2.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <thread>
#include <fstream>
#include <sstream>

#include "driver_harness.hpp"
#include "graintrace/pipeline/lock_file.hpp"
#include "slurm_cluster.hpp"

namespace graintrace::pipeline::test {
namespace {

using Names = std::set<std::string>;

/// Stages the slurm executor submitted ("submitted NAME as SLURM job ..." lines).
Names submitted(const std::string& output) {
  Names names;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind("submitted ", 0) == 0) names.insert(line.substr(10, line.find(" as SLURM job") - 10));
  return names;
}

/// Stages the slurm executor recorded as done ("done NAME (job ...)").
Names done(const std::string& output) {
  Names names;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind("done ", 0) == 0) names.insert(line.substr(5, line.find(" (job") - 5));
  return names;
}

/// a -> b (swept over 4 values) -> c per branch; b runs `program_b`, a shell wrapper of
/// gt-fake-stage that fails branch value=3 while the file fail-b3 exists.
std::string sweep_manifest() {
  return "pipeline: sweep\nrun_dir: run\nstages:\n"
         "  a:\n    program: gt-fake-stage\n    inputs: [file:seed.txt]\n    outputs: [a.txt]\n    params: {value: 1}\n"
         "  b:\n    program: ./flaky-stage.sh\n    inputs: [a]\n    outputs: [b.txt]\n    sweep: {value: [1, 2, 3, 4]}\n"
         "    params: {sleep_ms: 300}\n"
         "    slurm: {time: \"5\", cpus-per-task: 1}\n"
         "  c:\n    program: gt-fake-stage\n    inputs: [b]\n    outputs: [c.txt]\n";
}

void write_sweep(const Sandbox& box) {
  box.write("seed.txt", "seed data\n");
  box.write("manifest.yaml", sweep_manifest());
  box.write("flaky-stage.sh", "#!/bin/sh\n# gt-fake-stage, but branch value=3 fails (exit 3) while fail-b3 exists.\n"
                              "case \"$*\" in *b@value=3*) [ -e fail-b3 ] && { echo 'failing on purpose' >&2; exit 3; } ;; esac\n"
                              "exec '" + bin_program("gt-fake-stage").string() + "' \"$@\"\n");
  std::filesystem::permissions(box.path("flaky-stage.sh"), std::filesystem::perms::owner_all);
}

const Names k_sweep_stages = {"a",          "b[value=1]", "b[value=2]", "b[value=3]", "b[value=4]",
                              "c[value=1]", "c[value=2]", "c[value=3]", "c[value=4]"};

TEST(Slurm, SweepAsJobArraysEqualsLocalAndRerunsOnlyWhatFailed) {
  Sandbox box;
  GT_START_SLURM_OR_SKIP(cluster, box.path("cluster"));
  write_sweep(box);
  const auto local = run_driver(box.dir(), {"manifest.yaml", "--run-dir", "local", "-j", "2"});
  ASSERT_EQ(local.exit_code, 0) << local.output;

  // A failing branch: exit code 3, one line naming it, its log and its job output.
  box.write("fail-b3", "");
  const auto failed = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "--poll-interval", "0.2"});
  EXPECT_EQ(failed.exit_code, 3) << failed.output;
  const auto failure = line_with(failed.output, "gt-run: stage b[value=3] failed: job ");
  EXPECT_NE(failure.find("FAILED"), std::string::npos) << failed.output;
  EXPECT_NE(failure.find("exit code 3; log: run/b@value=3/stage.log, job output: run/.gt-run-slurm/b."),
            std::string::npos) << failed.output;
  EXPECT_EQ(submitted(failed.output), k_sweep_stages) << failed.output;
  EXPECT_FALSE(line_with(failed.output, "--array=0,1,2,3").empty()) << failed.output;
  EXPECT_FALSE(line_with(failed.output, "--dependency=aftercorr:").empty()) << "c's tasks wait for their own b\n"
                                                                              << failed.output;
  EXPECT_FALSE(line_with(failed.output, "--time=5 --cpus-per-task=1").empty()) << failed.output;
  const Names first_done = done(failed.output);
  EXPECT_TRUE(first_done.count("a")) << failed.output;
  EXPECT_FALSE(first_done.count("b[value=3]"));
  EXPECT_FALSE(first_done.count("c[value=3]"));
  EXPECT_EQ(cluster.queue(), "") << "jobs left queued after the failure";
  const auto status_failed = run_driver(box.dir(), {"manifest.yaml", "--status"});
  EXPECT_EQ(status_failed.exit_code, 0) << status_failed.output;
  EXPECT_NE(line_with(status_failed.output, "  b[value=3]: will run: ").find(" FAILED (NonZeroExitCode), exit code 3"),
            std::string::npos) << status_failed.output;

  // The rerun resubmits exactly what did not complete.
  std::filesystem::remove(box.path("fail-b3"));
  const auto rerun = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "--poll-interval", "0.2"});
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  Names expected;
  for (const auto& name : k_sweep_stages)
    if (!first_done.count(name)) expected.insert(name);
  EXPECT_EQ(submitted(rerun.output), expected) << rerun.output;
  EXPECT_EQ(done(rerun.output), expected) << rerun.output;

  // Same outputs as the local executor, byte for byte (the driver passes the same argv).
  for (const auto& folder : {"a/a.txt", "b@value=1/b.txt", "b@value=3/b.txt", "c@value=2/c.txt", "c@value=3/c.txt",
                             "c@value=4/c.txt"})
    EXPECT_EQ(box.read(std::string("run/") + folder), box.read(std::string("local/") + folder)) << folder;
  EXPECT_EQ(box.read("run/c@value=4/params.yaml"), box.read("local/c@value=4/params.yaml"));

  // Up to date afterwards, for both executors alike; the lock names each stage's job.
  const auto again = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "--poll-interval", "0.2"});
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(submitted(again.output), Names{}) << again.output;
  EXPECT_FALSE(line_with(again.output, "up to date (9)").empty()) << again.output;
  EXPECT_EQ(ran_stages(run_driver(box.dir(), {"manifest.yaml"}).output), Names{}) << "local disagrees on staleness";
  const auto lock = LockFile::load(box.path("run/gt-run.lock"));
  ASSERT_NE(lock.find("c[value=3]"), nullptr);
  EXPECT_NE(lock.find("c[value=3]")->job.find('_'), std::string::npos) << "an array task: ID_TASK";
  const auto status = run_driver(box.dir(), {"manifest.yaml", "--status"});
  EXPECT_FALSE(line_with(status.output, "  c[value=3]: up to date (made by SLURM job " + lock.find("c[value=3]")->job + ")")
                   .empty()) << status.output;
}

TEST(Slurm, UnchangedUpstreamRerunLeavesDownstreamUpToDateInItsJob) {
  Sandbox box;
  GT_START_SLURM_OR_SKIP(cluster, box.path("cluster"));
  write_sweep(box);
  ASSERT_EQ(run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "--poll-interval", "0.2"}).exit_code, 0);
  // a reruns and writes the same bytes: b and c are submitted behind it, and their jobs find
  // them up to date, as the local executor judges them once a has run.
  std::filesystem::remove(box.path("run/a/a.txt"));
  const auto rerun = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "--poll-interval", "0.2"});
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_EQ(submitted(rerun.output), k_sweep_stages) << rerun.output;
  EXPECT_EQ(done(rerun.output), Names{"a"}) << rerun.output;
  EXPECT_FALSE(line_with(rerun.output, "up to date c[value=2] (job ").empty()) << rerun.output;
}

TEST(Slurm, InterruptCancelsSubmittedJobs) {
  Sandbox box;
  GT_START_SLURM_OR_SKIP(cluster, box.path("cluster"));
  std::filesystem::create_directories(box.path("markers"));
  box.write("manifest.yaml", "pipeline: slow\nrun_dir: run\nstages:\n"
                             "  slow:\n    program: gt-fake-stage\n    outputs: [slow.txt]\n"
                             "    params: {sleep_ms: 60000, marker_dir: " + box.path("markers").string() + "}\n"
                             "  after:\n    program: gt-fake-stage\n    inputs: [slow]\n    outputs: [after.txt]\n");
  const pid_t driver = start_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "--poll-interval", "0.2"},
                                    box.path("driver.out"));
  ASSERT_TRUE(wait_for_file(box.path("markers/slow.start"), 60000)) << box.read("driver.out");
  kill(driver, SIGINT);
  const int code = wait_exit(driver, 60000);
  const auto output = box.read("driver.out");
  EXPECT_EQ(code, 130) << output;
  EXPECT_FALSE(line_with(output, "SIGINT received; cancelling 2 SLURM job(s)").empty()) << output;
  EXPECT_EQ(cluster.queue(), "") << "jobs left after Ctrl-C";
  const auto lock = LockFile::load(box.path("run/gt-run.lock"));
  EXPECT_EQ(lock.find("slow"), nullptr);
  EXPECT_FALSE(std::filesystem::exists(box.path("run/slow/slow.txt")));
  const auto status = run_driver(box.dir(), {"manifest.yaml", "--status"});
  EXPECT_NE(line_with(status.output, "  slow: will run: never run; job ").find(" CANCELLED (cancelled by gt-run)"),
            std::string::npos) << status.output;
}

TEST(Slurm, AfterTheDriverIsKilledARerunWaitsForItsJobs) {
  Sandbox box;
  GT_START_SLURM_OR_SKIP(cluster, box.path("cluster"));
  std::filesystem::create_directories(box.path("markers"));
  const auto manifest = [&](int sleep_ms) {
    box.write("manifest.yaml", "pipeline: slow\nrun_dir: run\nstages:\n"
                               "  slow:\n    program: gt-fake-stage\n    outputs: [slow.txt]\n"
                               "    params: {sleep_ms: " + std::to_string(sleep_ms) + ", marker_dir: " +
                               box.path("markers").string() + "}\n");
  };
  manifest(60000);
  const pid_t driver = start_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "--poll-interval", "0.2"},
                                    box.path("driver.out"));
  ASSERT_TRUE(wait_for_file(box.path("markers/slow.start"), 60000)) << box.read("driver.out");
  kill(driver, SIGKILL);
  ASSERT_EQ(wait_exit(driver), 128 + SIGKILL);
  // The job runs on; a new driver refuses the run folder while it does, naming it.
  const auto job = line_with(box.read("driver.out"), "submitted slow as SLURM job ");
  ASSERT_FALSE(job.empty()) << box.read("driver.out");
  const auto from = job.find("SLURM job ") + 10;
  const std::string id = job.substr(from, job.find(" (") - from);
  const auto refused = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm"});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("has SLURM jobs of an earlier gt-run (pid " + std::to_string(driver) +
                                ") still queued or running: " + id + "; wait for them"),
            std::string::npos) << refused.output;
  const auto status = run_driver(box.dir(), {"manifest.yaml", "--status"});
  EXPECT_NE(line_with(status.output, "  slow: will run: never run; job " + id + " RUNNING").find("output"),
            std::string::npos) << status.output;
  // Once it is gone, the rerun submits the stage again.
  ASSERT_EQ(run_program(box.dir(), {"scancel", id}).exit_code, 0);
  for (int i = 0; i < 200 && !cluster.queue().empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  manifest(0);
  const auto rerun = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "--poll-interval", "0.2"});
  EXPECT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_EQ(submitted(rerun.output), Names{"slow"}) << rerun.output;
}

TEST(SlurmErrors, MissingSbatchIsOneLineExitTwo) {
  Sandbox box;
  box.write("manifest.yaml", "pipeline: one\nrun_dir: run\nstages:\n  a:\n    program: gt-fake-stage\n"
                             "    outputs: [a.txt]\n");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", box.path("empty-bin").c_str(), 1);
  const auto result = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm"});
  setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_EQ(result.output, "--executor slurm: sbatch not found on PATH (the SLURM client tools: Debian package "
                           "slurm-client)\ngt-run: nothing was run\n");
  EXPECT_FALSE(std::filesystem::exists(box.path("run/gt-run.lock")));
  const auto jobs = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm", "-j", "2"});
  EXPECT_EQ(jobs.exit_code, 2) << jobs.output;
  EXPECT_NE(jobs.output.find("-j has no effect with --executor slurm"), std::string::npos) << jobs.output;
}

TEST(SlurmErrors, BadSlurmKeyNamesFileLineAndKey) {
  Sandbox box;
  box.write("manifest.yaml", "pipeline: one\nrun_dir: run\nstages:\n  a:\n    program: gt-fake-stage\n"
                             "    outputs: [a.txt]\n    slurm: {dependency: afterok:1, time: [1, 2]}\n");
  const auto result = run_driver(box.dir(), {"manifest.yaml", "--executor", "slurm"});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("manifest.yaml:7:13: stages.a.slurm.dependency: is set by gt-run itself"),
            std::string::npos) << result.output;
  EXPECT_NE(result.output.find("manifest.yaml:7:42: stages.a.slurm.time: expected a single value"), std::string::npos)
      << result.output;
  EXPECT_FALSE(std::filesystem::exists(box.path("run")));
}

}  // namespace
}  // namespace graintrace::pipeline::test
