// The plan as a Makefile (gt-run --emit-makefile, docs/make.md): on the driver tests' tiny
// gt-fake-stage pipeline (with a sweep, and a run folder whose name holds spaces, quotes, a `#`
// and a `$`), `make -j 2` writes the same bytes as gt-run, a second make does nothing, a
// changed parameter reruns exactly that stage and its consumers, an interrupted make leaves
// no finished-looking output, and `clean` removes only what the rules write.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "driver_harness.hpp"
#include "graintrace/io/atomic.hpp"

namespace graintrace::pipeline::test {
namespace {

/// seed.txt -> a -> b (swept over value) -> c, and d on its own.
std::string manifest(const std::string& c_params = "{value: 5}", const std::string& d_params = "{value: 4}") {
  return "pipeline: chain\nrun_dir: run\nstages:\n"
         "  a:\n    program: gt-fake-stage\n    inputs: [file:seed.txt]\n    outputs: [a.txt]\n    params: {value: 1}\n"
         "  b:\n    program: gt-fake-stage\n    inputs: [a]\n    outputs: [b.txt]\n    sweep: {value: [2, 3]}\n"
         "  c:\n    program: gt-fake-stage\n    inputs: [b/b.txt, a]\n    outputs: [c.txt]\n    params: " + c_params + "\n"
         "  d:\n    program: gt-fake-stage\n    outputs: [d.txt]\n    params: " + d_params + "\n";
}

const std::string k_make_run = "mk run 'q' \"x\" #1 $HOME";  // quoted for make and the shell, or it breaks

/// Every regular file under `folder` but the driver's own (dot files), relative path -> bytes.
std::map<std::string, std::string> outputs_in(const std::filesystem::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    const auto name = entry.path().filename().string();
    if (!entry.is_regular_file() || name.front() == '.' || name == "stage.log" || name == "gt-run.lock") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    files[entry.path().lexically_relative(folder).string()] = text.str();
  }
  return files;
}

/// Output file (relative to the run folder) -> mtime, for the stage outputs only.
std::map<std::string, std::filesystem::file_time_type> stamps(const std::filesystem::path& folder) {
  std::map<std::string, std::filesystem::file_time_type> times;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    const auto name = entry.path().filename().string();
    if (entry.is_regular_file() && name.size() > 4 && name.substr(name.size() - 4) == ".txt")
      times[entry.path().lexically_relative(folder).string()] = entry.last_write_time();
  }
  return times;
}

std::set<std::string> changed(const std::map<std::string, std::filesystem::file_time_type>& before,
                              const std::map<std::string, std::filesystem::file_time_type>& after) {
  std::set<std::string> names;
  for (const auto& [name, time] : after)
    if (const auto found = before.find(name); found == before.end() || found->second != time) names.insert(name);
  return names;
}

struct Study {
  Sandbox box;
  Study() {
    box.write("seed.txt", "seed data\n");
    box.write("manifest.yaml", manifest());
  }
  void emit() const {
    const auto result = run_driver(box.dir(), {"manifest.yaml", "--run-dir", k_make_run, "--emit-makefile", "-o", "study.mk"});
    ASSERT_EQ(result.exit_code, 0) << result.output;
  }
  [[nodiscard]] DriverResult make(std::vector<std::string> args = {}) const {
    args.insert(args.begin(), {"make", "-f", "study.mk"});
    return run_program(box.dir(), args);
  }
  [[nodiscard]] std::filesystem::path run() const { return box.path(k_make_run); }
};

TEST(Make, EmittedMakefileMatchesDriverAndRerunIsNoOp) {
  Study study;
  const auto driver = run_driver(study.box.dir(), {"manifest.yaml", "--run-dir", "gt"});
  ASSERT_EQ(driver.exit_code, 0) << driver.output;
  study.emit();
  const auto mk = study.box.read("study.mk");
  EXPECT_NE(mk.find(".DELETE_ON_ERROR:"), std::string::npos);
  EXPECT_EQ(mk.find("$(MAKE)"), std::string::npos) << "no recursive make";
  const auto first = study.make({"-j", "2"});
  ASSERT_EQ(first.exit_code, 0) << first.output << "\n" << mk;
  const auto ours = outputs_in(study.run());
  EXPECT_EQ(ours, outputs_in(study.box.path("gt"))) << "make and gt-run wrote different files or bytes";
  EXPECT_EQ(ours.size(), 12u);  // 6 stages (b and c have two branches each): output + params.yaml
  EXPECT_TRUE(ours.count("b@value=3/b.txt")) << mk;

  const auto before = stamps(study.run());
  EXPECT_EQ(study.make({"-q"}).exit_code, 0) << "make -q: not up to date";
  const auto second = study.make({"-j", "2"});
  EXPECT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("Nothing to be done"), std::string::npos) << second.output;
  EXPECT_EQ(changed(before, stamps(study.run())), std::set<std::string>{});
  study.emit();  // re-emitting an unchanged manifest touches nothing
  EXPECT_EQ(study.make({"-q"}).exit_code, 0) << "re-emitting made the study stale";
}

TEST(Make, ChangedParameterRerunsThatStageAndItsConsumers) {
  Study study;
  study.emit();
  ASSERT_EQ(study.make({"-j", "2"}).exit_code, 0);
  auto before = stamps(study.run());

  study.box.write("manifest.yaml", manifest("{value: 6}"));  // c changes: both its branches rerun
  study.emit();
  auto result = study.make({"-j", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(changed(before, stamps(study.run())),
            (std::set<std::string>{"c@value=2/c.txt", "c@value=3/c.txt"}));
  EXPECT_NE(study.box.read(k_make_run + "/c@value=2/c.txt").find("value: 6.000000"), std::string::npos);

  before = stamps(study.run());
  study.box.write("seed.txt", "other seed\n");  // a file input: everything downstream of it
  result = study.make({"-j", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_EQ(changed(before, stamps(study.run())),
            (std::set<std::string>{"a/a.txt", "b@value=2/b.txt", "b@value=3/b.txt", "c@value=2/c.txt",
                                   "c@value=3/c.txt"}));

  // The same edits under gt-run give the same bytes.
  const auto driver = run_driver(study.box.dir(), {"manifest.yaml", "--run-dir", "gt"});
  ASSERT_EQ(driver.exit_code, 0) << driver.output;
  EXPECT_EQ(outputs_in(study.run()), outputs_in(study.box.path("gt")));
}

TEST(Make, InterruptedMakeLeavesNoFinishedLookingOutput) {
  Study study;
  study.box.write("manifest.yaml", manifest("{value: 5}", "{value: 4, sleep_ms: 20000, marker_dir: markers}"));
  std::filesystem::create_directories(study.box.path("markers"));
  study.emit();
  for (const int sig : {SIGINT, SIGKILL}) {
    const pid_t make = start_program(study.box.dir(), {"make", "-f", "study.mk", "-j", "2", "d"}, study.box.path("make.out"));
    ASSERT_TRUE(wait_for_file(study.box.path("markers/d.start"))) << study.box.read("make.out");
    kill(-make, sig);  // the whole job, as Ctrl-C or a kill of the job's group does
    EXPECT_NE(wait_exit(make), 0);
    std::filesystem::remove(study.box.path("markers/d.start"));
    EXPECT_FALSE(std::filesystem::exists(study.run() / "d/d.txt")) << "signal " << sig;
    for (const auto& entry : std::filesystem::directory_iterator(study.run() / "d"))
      EXPECT_TRUE(entry.path().filename() == "params.yaml" || entry.path().filename() == "stage.log" ||
                  io::is_temporary_name(entry.path().filename().string()))
          << entry.path();
  }
}

TEST(Make, CleanRemovesOnlyWhatTheRulesWrite) {
  Study study;
  study.emit();
  ASSERT_EQ(study.make({"-j", "2"}).exit_code, 0);
  study.box.write(k_make_run + "/mine.txt", "not a stage's\n");
  const auto clean = study.make({"clean"});
  ASSERT_EQ(clean.exit_code, 0) << clean.output;
  EXPECT_EQ(outputs_in(study.run()), (std::map<std::string, std::string>{{"mine.txt", "not a stage's\n"}}));
  EXPECT_EQ(study.box.read("seed.txt"), "seed data\n");
  // Parameter files removed by clean come back from their own rules.
  const auto again = study.make({"-j", "2"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(outputs_in(study.run()).size(), 13u);
}

TEST(Make, BadPathIsOneLineNamingIt) {
  Study study;
  const auto result = run_driver(study.box.dir(), {"manifest.yaml", "--run-dir", "a:b", "--emit-makefile"});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("'a:b/"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("manifest.yaml: stages.a (a) output: path 'a:b/a/a.txt'"), std::string::npos)
      << result.output;
  EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 2) << "one line, then 'nothing was run'";
  EXPECT_FALSE(std::filesystem::exists(study.box.path("a:b"))) << "nothing written";
}

}  // namespace
}  // namespace graintrace::pipeline::test
