// End-to-end runs of gt-run with gt-fake-stage: what runs the first and second time, what a
// change reruns, --explain/--dry-run, kills and signals midway, -j concurrency, the run
// folder lock, sweeps, stage selection and failures.
#include <gtest/gtest.h>

#include "graintrace/io/atomic.hpp"
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "driver_harness.hpp"
#include "graintrace/pipeline/lock_file.hpp"

namespace graintrace::pipeline::test {
namespace {

using Names = std::set<std::string>;

/// seed.txt -> a -> b -> c, and d on its own; `b_params` is b's params mapping.
std::string chain_manifest(const std::string& b_params = "{value: 2}", const std::string& a_params = "{value: 1}") {
  return "pipeline: chain\nrun_dir: run\nstages:\n"
         "  a:\n    program: gt-fake-stage\n    inputs: [file:seed.txt]\n    outputs: [a.txt]\n    params: " + a_params + "\n"
         "  b:\n    program: gt-fake-stage\n    inputs: [a]\n    outputs: [b.txt]\n    params: " + b_params + "\n"
         "  c:\n    program: gt-fake-stage\n    inputs: [b/b.txt]\n    outputs: [c.txt]\n"
         "  d:\n    program: gt-fake-stage\n    outputs: [d.txt]\n    params: {value: 4}\n";
}

/// A sandbox holding seed.txt and the chain manifest.
struct Chain {
  Sandbox box;
  Chain() {
    box.write("seed.txt", "seed data\n");
    box.write("manifest.yaml", chain_manifest());
  }
  [[nodiscard]] DriverResult gt(std::vector<std::string> args = {}) const {
    args.insert(args.begin(), "manifest.yaml");
    return run_driver(box.dir(), args);
  }
  /// Runs and expects success; returns the stages that ran.
  [[nodiscard]] Names ran(std::vector<std::string> args = {}) const {
    const auto result = gt(std::move(args));
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return ran_stages(result.output);
  }
  [[nodiscard]] std::string markers() const {
    std::filesystem::create_directories(box.path("markers"));
    return box.path("markers").string();
  }
};

std::vector<std::string> temporaries(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const auto name = entry.path().filename().string();
    if (graintrace::io::is_temporary_name(name)) names.push_back(name);
  }
  return names;
}

TEST(Run, FirstRunRunsAllSecondRunsNone) {
  Chain chain;
  EXPECT_EQ(chain.ran(), (Names{"a", "b", "c", "d"}));
  EXPECT_NE(chain.box.read("run/c/c.txt").find("seed data"), std::string::npos) << "c did not see a's input";
  EXPECT_NE(chain.box.read("run/c/c.txt").find("value: 2.000000"), std::string::npos);
  const auto second = chain.gt();
  EXPECT_EQ(second.exit_code, 0);
  EXPECT_EQ(ran_stages(second.output), Names{});
  EXPECT_FALSE(line_with(second.output, "up to date (4): a, b, c, d").empty()) << second.output;
  EXPECT_FALSE(line_with(second.output, "c: run/c/c.txt").empty()) << second.output;
  const auto explain = chain.gt({"--explain"});
  for (const auto* stage : {"a", "b", "c", "d"})
    EXPECT_FALSE(line_with(explain.output, std::string(stage) + ": up to date").empty()) << explain.output;
}

TEST(Run, ExplainSaysWhy) {
  Chain chain;
  const auto before = chain.gt({"--explain"});
  EXPECT_FALSE(line_with(before.output, "a: will run: never run").empty()) << before.output;
  EXPECT_FALSE(line_with(before.output, "b: will run: never run; upstream a will run").empty()) << before.output;
  EXPECT_FALSE(std::filesystem::exists(chain.box.path("run"))) << "--explain ran something";
  ASSERT_EQ(chain.ran().size(), 4u);

  chain.box.write("seed.txt", "other seed\n");
  chain.box.write("manifest.yaml", chain_manifest("{value: 3}"));
  std::filesystem::remove(chain.box.path("run/d/d.txt"));
  const auto after = chain.gt({"--explain"});
  EXPECT_EQ(after.exit_code, 0);
  EXPECT_FALSE(line_with(after.output, "a: will run: input seed.txt changed").empty()) << after.output;
  EXPECT_FALSE(line_with(after.output, "b: will run: params changed; upstream a will run").empty()) << after.output;
  EXPECT_FALSE(line_with(after.output, "c: will run: upstream b will run").empty()) << after.output;
  EXPECT_FALSE(line_with(after.output, "d: will run: output d.txt missing").empty()) << after.output;
  EXPECT_EQ(ran_stages(after.output), Names{}) << "--explain ran something";

  ASSERT_EQ(chain.ran().size(), 4u);
  EXPECT_FALSE(line_with(chain.gt({"--explain", "--force", "--only", "d"}).output, "d: will run: forced").empty());
}

// Issue 13 §7: every file a stage writes is an output the driver tracks, side files included.
TEST(Run, DeletedOrChangedSideFileRerunsItsStage) {
  Chain chain;
  std::string text = chain_manifest();
  text.replace(text.find("params: {value: 4}"), std::string("params: {value: 4}").size(),
               "params: {value: 4, side_file: d.side}");
  chain.box.write("manifest.yaml", text);
  ASSERT_EQ(chain.ran().size(), 4u);
  ASSERT_TRUE(std::filesystem::exists(chain.box.path("run/d/d.side")));
  EXPECT_EQ(chain.ran(), Names{});
  std::filesystem::remove(chain.box.path("run/d/d.side"));
  const auto explain = chain.gt({"--explain"});
  EXPECT_FALSE(line_with(explain.output, "d: will run: output d.side missing").empty()) << explain.output;
  EXPECT_EQ(chain.ran(), Names{"d"});
  chain.box.write("run/d/d.side", "edited by hand\n");
  EXPECT_FALSE(line_with(chain.gt({"--explain"}).output, "d: will run: output d.side changed").empty());
  EXPECT_EQ(chain.ran(), Names{"d"});
}

TEST(Run, ProgramChangeReruns) {
  Sandbox box;
  std::filesystem::copy_file(bin_program("gt-fake-stage"), box.path("my-stage"));
  std::filesystem::permissions(box.path("my-stage"), std::filesystem::perms::owner_all);
  box.write("manifest.yaml", "pipeline: p\nrun_dir: run\nstages:\n  a:\n    program: ./my-stage\n    outputs: [a.txt]\n");
  ASSERT_EQ(run_driver(box.dir(), {"manifest.yaml"}).exit_code, 0);
  EXPECT_EQ(ran_stages(run_driver(box.dir(), {"manifest.yaml"}).output), Names{});
  std::ofstream(box.path("my-stage"), std::ios::app | std::ios::binary) << "new build";
  EXPECT_FALSE(line_with(run_driver(box.dir(), {"manifest.yaml", "--explain"}).output, "a: will run: program changed").empty());
  EXPECT_EQ(ran_stages(run_driver(box.dir(), {"manifest.yaml"}).output), Names{"a"});
}

TEST(Run, ChangingParamRerunsThatStageAndDownstreamOnly) {
  Chain chain;
  ASSERT_EQ(chain.ran().size(), 4u);
  chain.box.write("manifest.yaml", chain_manifest("{value: 5}"));
  EXPECT_EQ(chain.ran(), (Names{"b", "c"}));
  EXPECT_NE(chain.box.read("run/c/c.txt").find("value: 5.000000"), std::string::npos);
  EXPECT_EQ(chain.ran(), Names{});
}

TEST(Run, TouchingFilesWithoutChangingThemRerunsNothing) {
  Chain chain;
  ASSERT_EQ(chain.ran().size(), 4u);
  for (const auto* file : {"seed.txt", "run/a/a.txt", "run/b/b.txt"}) {
    const auto path = chain.box.path(file);
    std::filesystem::last_write_time(path, std::filesystem::last_write_time(path) + std::chrono::seconds(30));
  }
  EXPECT_EQ(chain.ran(), Names{});
}

TEST(Run, UpstreamReproducingTheSameBytesStopsThere) {
  Chain chain;
  ASSERT_EQ(chain.ran().size(), 4u);
  std::filesystem::remove(chain.box.path("run/a/a.txt"));
  EXPECT_EQ(chain.ran(), Names{"a"});
  // sleep_ms changes a's params but not the bytes it writes.
  chain.box.write("manifest.yaml", chain_manifest("{value: 2}", "{value: 1, sleep_ms: 1}"));
  const auto result = chain.gt();
  EXPECT_EQ(ran_stages(result.output), Names{"a"});
  EXPECT_FALSE(line_with(result.output, "up to date b").empty()) << result.output;
}

TEST(Run, PrintedCommandLineRerunsTheStageByHand) {
  Chain chain;
  const auto result = chain.gt();
  ASSERT_EQ(result.exit_code, 0);
  const auto first = result.output.find("run a (");
  ASSERT_NE(first, std::string::npos) << result.output;
  std::string command;
  std::getline(std::istringstream(result.output.substr(result.output.find('\n', first) + 1)) >> std::ws, command);
  EXPECT_NE(command.find(" -i seed.txt -o run/a/a.txt --params run/a/params.yaml --log-file run/a/stage.log --fingerprint "),
            std::string::npos) << command;
  EXPECT_EQ(chain.box.read("run/a/params.yaml"), "await_ms: 0\nawait_starts: 0\nfail: false\nmarker_dir: \"\"\nside_file: \"\"\nsleep_ms: 0\nvalue: 1.0\n");
  const std::string expected = chain.box.read("run/a/a.txt");
  std::filesystem::remove(chain.box.path("run/a/a.txt"));
  ASSERT_EQ(std::system(("cd '" + chain.box.dir().string() + "' && " + command).c_str()), 0) << command;
  EXPECT_EQ(chain.box.read("run/a/a.txt"), expected);
  EXPECT_EQ(chain.ran(), Names{}) << "the hand-made output should count as up to date";
}

TEST(Run, DryRunListsCommandsAndRunsNothing) {
  Chain chain;
  const auto result = chain.gt({"--dry-run"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_FALSE(line_with(result.output, "would run c:").empty()) << result.output;
  EXPECT_FALSE(line_with(result.output, "-i run/b/b.txt -o run/c/c.txt --params run/c/params.yaml").empty())
      << result.output;
  EXPECT_FALSE(line_with(result.output, "4 of 4 selected stage(s) would run").empty()) << result.output;
  EXPECT_FALSE(std::filesystem::exists(chain.box.path("run")));
}

/// Starts the chain with b changed to sleep `sleep_ms` midway; returns (driver pid, b's pid).
std::pair<pid_t, pid_t> start_slow_b(const Chain& chain, int sleep_ms) {
  chain.box.write("manifest.yaml",
                  chain_manifest("{value: 5, sleep_ms: " + std::to_string(sleep_ms) + ", marker_dir: " + chain.markers() + "}"));
  const pid_t driver = start_driver(chain.box.dir(), {"manifest.yaml"}, chain.box.path("driver.out"));
  EXPECT_TRUE(wait_for_file(chain.box.path("markers/b.start"))) << chain.box.read("driver.out");
  return {driver, read_marker(chain.box.path("markers/b.start")).pid};
}

/// After an interrupted b: the old output is intact, and a rerun completes b and c.
void expect_rerun_completes(const Chain& chain) {
  EXPECT_FALSE(std::filesystem::exists(chain.box.path("markers/b.end"))) << "b was not stopped";
  EXPECT_NE(chain.box.read("run/b/b.txt").find("value: 2.000000"), std::string::npos) << "b's previous output was damaged";
  EXPECT_NO_THROW((void)LockFile::load(chain.box.path("run/gt-run.lock")));
  EXPECT_EQ(chain.ran(), (Names{"b", "c"}));
  EXPECT_NE(chain.box.read("run/b/b.txt").find("value: 5.000000"), std::string::npos);
  EXPECT_TRUE(temporaries(chain.box.path("run/b")).empty());
  EXPECT_EQ(chain.ran(), Names{});
}

TEST(Run, KillingAStageMidwayKeepsItsOutputAndARerunCompletesIt) {
  Chain chain;
  ASSERT_EQ(chain.ran().size(), 4u);
  const auto [driver, stage] = start_slow_b(chain, 1000);
  ASSERT_GT(stage, 0);
  kill(stage, SIGKILL);
  EXPECT_EQ(wait_exit(driver), 1);
  const std::string output = chain.box.read("driver.out");
  EXPECT_FALSE(line_with(output, "stage b failed: exit code 137; log: run/b/stage.log").empty()) << output;
  EXPECT_FALSE(temporaries(chain.box.path("run/b")).empty()) << "the fake stage should have left a temporary";
  expect_rerun_completes(chain);
}

TEST(Run, KillingTheDriverStopsItsStagesAndARerunCompletesThem) {
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);  // orphaned stages become ours to wait for
  Chain chain;
  ASSERT_EQ(chain.ran().size(), 4u);
  const auto [driver, stage] = start_slow_b(chain, 1000);
  ASSERT_GT(stage, 0);
  kill(driver, SIGKILL);
  EXPECT_EQ(wait_exit(driver), 128 + SIGKILL);
  EXPECT_EQ(wait_exit(stage, 5000), 128 + SIGTERM) << "PR_SET_PDEATHSIG should have stopped the stage";
  expect_rerun_completes(chain);
}

TEST(Run, SigtermIsForwardedAndTheDriverExits143) {
  Chain chain;
  ASSERT_EQ(chain.ran().size(), 4u);
  const auto [driver, stage] = start_slow_b(chain, 1000);
  kill(driver, SIGTERM);
  EXPECT_EQ(wait_exit(driver), 143);
  EXPECT_NE(chain.box.read("driver.out").find("interrupted"), std::string::npos) << chain.box.read("driver.out");
  expect_rerun_completes(chain);
}

TEST(Run, SigintIsForwardedAndTheDriverExits130) {
  Chain chain;
  ASSERT_EQ(chain.ran().size(), 4u);
  const auto [driver, stage] = start_slow_b(chain, 1000);
  kill(driver, SIGINT);
  EXPECT_EQ(wait_exit(driver), 130);
  expect_rerun_completes(chain);
}

TEST(Run, SecondDriverOnTheSameRunDirIsRefused) {
  Chain chain;
  const auto [driver, stage] = start_slow_b(chain, 600);
  const auto second = chain.gt();
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_FALSE(line_with(second.output, "run directory run is in use by another gt-run (pid " + std::to_string(driver)).empty())
      << second.output;
  EXPECT_EQ(wait_exit(driver), 0) << chain.box.read("driver.out");
}

/// Two independent stages x and y, each sleeping; returns whether their runs overlapped.
// Each stage waits for both start markers (at most await_ms): under -j2 they then overlap
// however slowly a loaded machine starts the second (a fixed 300 ms sleep did not, under
// load); under -j1 the first waits out its await_ms alone and ends before the second starts.
bool independent_stages_overlap(const std::string& jobs, int await_ms) {
  Sandbox box;
  std::filesystem::create_directories(box.path("markers"));
  const std::string params = "    params: {sleep_ms: 50, await_starts: 2, await_ms: " + std::to_string(await_ms) +
                             ", marker_dir: " + box.path("markers").string() + "}\n";
  box.write("manifest.yaml", "pipeline: p\nrun_dir: run\nstages:\n"
                             "  x:\n    program: gt-fake-stage\n    outputs: [x.txt]\n" + params +
                             "  y:\n    program: gt-fake-stage\n    outputs: [y.txt]\n" + params);
  const auto result = run_driver(box.dir(), {"manifest.yaml", "-j", jobs});
  EXPECT_EQ(result.exit_code, 0) << result.output;
  const auto x0 = read_marker(box.path("markers/x.start")), x1 = read_marker(box.path("markers/x.end"));
  const auto y0 = read_marker(box.path("markers/y.start")), y1 = read_marker(box.path("markers/y.end"));
  return std::max(x0.time_ns, y0.time_ns) < std::min(x1.time_ns, y1.time_ns);
}

TEST(Run, JobsRunIndependentStagesConcurrently) {
  EXPECT_TRUE(independent_stages_overlap("2", 60000));
  EXPECT_FALSE(independent_stages_overlap("1", 500));
}

TEST(Run, SweepExpandsIntoParallelBranches) {
  Chain chain;
  const std::string markers = chain.markers();
  chain.box.write("manifest.yaml",
                  "pipeline: s\nrun_dir: run\nstages:\n"
                  "  a:\n    program: gt-fake-stage\n    inputs: [file:seed.txt]\n    outputs: [a.txt]\n"
                  "  b:\n    program: gt-fake-stage\n    inputs: [a]\n    outputs: [b.txt]\n"
                  "    params: {sleep_ms: 50, await_starts: 2, await_ms: 60000, marker_dir: " + markers +
                  "}\n    sweep: {value: [0.1, 0.3]}\n"
                  "  c:\n    program: gt-fake-stage\n    inputs: [b]\n    outputs: [c.txt]\n"
                  "    sweep: {fail: [false], value: [7, 8]}\n");
  // `value` is swept by both b and c, so branch names qualify it with the stage.
  EXPECT_EQ(chain.ran({"-j", "2"}),
            (Names{"a", "b[b.value=0.1]", "b[b.value=0.3]", "c[b.value=0.1,fail=false,c.value=7]",
                   "c[b.value=0.1,fail=false,c.value=8]", "c[b.value=0.3,fail=false,c.value=7]",
                   "c[b.value=0.3,fail=false,c.value=8]"}));
  EXPECT_NE(chain.box.read("run/b@b.value=0.1/b.txt").find("value: 0.100000"), std::string::npos);
  const std::string c = chain.box.read("run/c@b.value=0.3,fail=false,c.value=8/c.txt");
  EXPECT_NE(c.find("value: 8.000000\ninput:\nvalue: 0.300000"), std::string::npos) << c;
  const auto b1 = read_marker(chain.box.path("markers/b@b.value=0.1.start"));
  const auto b1_end = read_marker(chain.box.path("markers/b@b.value=0.1.end"));
  const auto b3 = read_marker(chain.box.path("markers/b@b.value=0.3.start"));
  const auto b3_end = read_marker(chain.box.path("markers/b@b.value=0.3.end"));
  EXPECT_LT(std::max(b1.time_ns, b3.time_ns), std::min(b1_end.time_ns, b3_end.time_ns)) << "branches did not run in parallel";
  EXPECT_EQ(chain.ran(), Names{});
  EXPECT_EQ(chain.ran({"--only", "b[b.value=0.3]", "--force"}), Names{"b[b.value=0.3]"});
  EXPECT_EQ(chain.ran({"--only", "b", "--force"}), (Names{"b[b.value=0.1]", "b[b.value=0.3]"}));
}

TEST(Run, VariantsBranchOnlyTheStagesTheyReachAndStarInputsReadEveryBranch) {
  Chain chain;
  // a -> b -> c, and d reads every branch of c. One setting at a time about the params:
  // a.value (reaches a, b, c), b.value twice, and a group setting a and c together.
  chain.box.write("manifest.yaml",
                  "pipeline: v\nrun_dir: run\nstages:\n"
                  "  a:\n    program: gt-fake-stage\n    inputs: [file:seed.txt]\n    outputs: [a.txt]\n"
                  "    params: {value: 1}\n"
                  "  b:\n    program: gt-fake-stage\n    inputs: [a]\n    outputs: [b.txt]\n    params: {value: 10}\n"
                  "  c:\n    program: gt-fake-stage\n    inputs: [b, a]\n    outputs: [c.txt]\n"
                  "  d:\n    program: gt-fake-stage\n    inputs: ['c[*]/c.txt']\n    outputs: [d.txt]\n"
                  "variants:\n"
                  "  - {a.value: [2]}\n"
                  "  - {b.value: [20, 30]}\n"
                  "  - {a.value: [3], c.value: [5]}\n");
  const Names expected{"a", "a[a.value=2]", "a[a.value=3]",
                       "b", "b[a.value=2]", "b[b.value=20]", "b[b.value=30]", "b[a.value=3]",
                       "c", "c[a.value=2]", "c[b.value=20]", "c[b.value=30]", "c[a.value=3,c.value=5]", "d"};
  EXPECT_EQ(chain.ran({"-j", "2"}), expected);
  // Each branch reads its own variant's upstream, and the params the variant overrides.
  const std::string c20 = chain.box.read("run/c@b.value=20/c.txt");
  EXPECT_EQ(c20, "value: 0.000000\ninput:\nvalue: 20.000000\ninput:\nvalue: 1.000000\ninput:\nseed data\n"
                 "input:\nvalue: 1.000000\ninput:\nseed data\n");
  const std::string c3 = chain.box.read("run/c@a.value=3,c.value=5/c.txt");
  EXPECT_EQ(c3.rfind("value: 5.000000\ninput:\nvalue: 10.000000\ninput:\nvalue: 3.000000", 0), 0u) << c3;
  // d: one input per branch of c, the reference first, then in plan order.
  const std::string d = chain.box.read("run/d/d.txt");
  std::vector<std::size_t> at;
  // (Plan order: the variants reaching b from a follow those b has of its own.)
  for (const std::string branch : {"value: 0.000000\ninput:\nvalue: 10.000000\ninput:\nvalue: 1.000000",
                                   "value: 0.000000\ninput:\nvalue: 20.000000", "value: 0.000000\ninput:\nvalue: 30.000000",
                                   "value: 0.000000\ninput:\nvalue: 10.000000\ninput:\nvalue: 2.000000",
                                   "value: 5.000000\ninput:\nvalue: 10.000000\ninput:\nvalue: 3.000000"}) {
    at.push_back(d.find("input:\n" + branch));
    EXPECT_NE(at.back(), std::string::npos) << branch << "\n" << d;
  }
  EXPECT_TRUE(std::is_sorted(at.begin(), at.end())) << d;
  EXPECT_EQ(chain.ran(), Names{});
  // Changing one variant's value reruns its branches and the reader of every branch only.
  chain.box.write("manifest.yaml", chain.box.read("manifest.yaml").replace(
                                       chain.box.read("manifest.yaml").find("[20, 30]"), 8, "[20, 40]"));
  EXPECT_EQ(chain.ran(), (Names{"b[b.value=40]", "c[b.value=40]", "d"}));
}

TEST(Run, EachBranchIsFinishedBeforeTheNextStarts) {
  Chain chain;
  chain.box.write("manifest.yaml",
                  "pipeline: d\nrun_dir: run\nstages:\n"
                  "  a:\n    program: gt-fake-stage\n    inputs: [file:seed.txt]\n    outputs: [a.txt]\n"
                  "  b:\n    program: gt-fake-stage\n    inputs: [a]\n    outputs: [b.txt]\n    sweep: {value: [1, 2]}\n"
                  "  c:\n    program: gt-fake-stage\n    inputs: [b]\n    outputs: [c.txt]\n");
  const auto result = chain.gt({"-j", "1"});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::vector<std::string> order;
  std::istringstream lines(result.output);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("run ", 0) == 0) order.push_back(line.substr(4, line.find(" (") - 4));
  EXPECT_EQ(order, (std::vector<std::string>{"a", "b[value=1]", "c[value=1]", "b[value=2]", "c[value=2]"}))
      << result.output;
}

TEST(Run, OnlyUntilAndForceSelectStages) {
  Chain chain;
  ASSERT_EQ(chain.ran().size(), 4u);
  EXPECT_EQ(chain.ran({"--only", "b", "--force"}), Names{"b"});
  EXPECT_EQ(chain.ran({"--until", "b", "--force"}), (Names{"a", "b"}));
  EXPECT_EQ(chain.ran({"--only", "b", "--only", "d", "--force"}), (Names{"b", "d"}));
  EXPECT_EQ(chain.ran({"--force"}), (Names{"a", "b", "c", "d"}));
  EXPECT_EQ(chain.ran({"--only", "c"}), Names{});
  chain.box.write("manifest.yaml", chain_manifest("{value: 2}", "{value: 9}"));
  EXPECT_EQ(chain.ran({"--only", "b"}), Names{}) << "a is stale but not selected, and b's input is unchanged";
  EXPECT_EQ(chain.ran({"--until", "c"}), (Names{"a", "b", "c"}));
  const auto unknown = chain.gt({"--only", "nosuch"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_FALSE(line_with(unknown.output, "--only nosuch: no such stage").empty()) << unknown.output;
}

TEST(Run, FailingStageStopsSchedulingAndGivesItsExitCode) {
  Chain chain;
  const std::string markers = chain.markers();
  const auto manifest = [&](const char* fail) {
    return "pipeline: f\nrun_dir: run\nstages:\n"
           "  f:\n    program: gt-fake-stage\n    outputs: [f.txt]\n    params: {sleep_ms: 100, fail: " + std::string(fail) + "}\n"
           "  g:\n    program: gt-fake-stage\n    outputs: [g.txt]\n    params: {sleep_ms: 500, marker_dir: " + markers + "}\n"
           "  h:\n    program: gt-fake-stage\n    inputs: [f]\n    outputs: [h.txt]\n";
  };
  chain.box.write("manifest.yaml", manifest("true"));
  const auto failed = chain.gt({"-j", "2"});
  EXPECT_EQ(failed.exit_code, 3) << failed.output;
  EXPECT_FALSE(line_with(failed.output, "stage f failed: exit code 3; log: run/f/stage.log").empty()) << failed.output;
  EXPECT_NE(chain.box.read("run/f/stage.log").find("asked to fail"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(chain.box.path("markers/g.end"))) << "the running stage was not waited for";
  EXPECT_EQ(ran_stages(failed.output), (Names{"f", "g"}));
  EXPECT_FALSE(line_with(failed.output, "not run (1): h").empty()) << failed.output;
  chain.box.write("manifest.yaml", manifest("false"));
  EXPECT_EQ(chain.ran({"-j", "2"}), (Names{"f", "h"}));
}

}  // namespace
}  // namespace graintrace::pipeline::test
