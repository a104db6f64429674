// The emitted Makefile with the real stages on the stage tests' tiny scene (150 spheres,
// compacted, a short triaxial leg, its XDMF): `make -j 2` against gt-run, every HDF5 output
// equal under h5diff with /provenance aside (its host, time, command line and fingerprint
// vary by run) and the XDMF byte for byte; `make -q` then says up to date; a changed triax
// parameter reruns triax and the XDMF only.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "driver_harness.hpp"

namespace graintrace::pipeline::test {
namespace {

std::string manifest(const std::string& final_strain) {
  return "pipeline: tiny\nrun_dir: run\nstages:\n"
         "  pack:\n    program: gt-pack\n    outputs: [packing.h5]\n    params: {count: 150, solid_fraction: 0.45}\n"
         "  compact:\n    program: gt-compact\n    inputs: [pack]\n    outputs: [compacted.h5]\n"
         "  triax:\n    program: gt-triax\n    inputs: [compact]\n    outputs: [triax.h5]\n"
         "    params: {final_strain: " + final_strain + ", snapshot_strains: [0.0]}\n"
         "  paraview:\n    program: gt-xdmf\n    inputs: [triax]\n    outputs: [triax.xdmf]\n";
}

const char* const k_outputs[] = {"pack/packing.h5", "compact/compacted.h5", "triax/triax.h5", "paraview/triax.xdmf"};

std::map<std::string, std::filesystem::file_time_type> stamps(const std::filesystem::path& run) {
  std::map<std::string, std::filesystem::file_time_type> times;
  for (const auto* output : k_outputs) times[output] = std::filesystem::last_write_time(run / output);
  return times;
}

TEST(MakeStages, TinySceneUnderMakeEqualsGtRun) {
  setenv("OMP_NUM_THREADS", "1", 1);  // the children inherit it: cheap on a shared machine
  Sandbox box;
  box.write("tiny.yaml", manifest("0.0005"));
  const auto driver = run_driver(box.dir(), {"tiny.yaml", "--run-dir", "gt"});
  ASSERT_EQ(driver.exit_code, 0) << driver.output;
  const auto emit = run_driver(box.dir(), {"tiny.yaml", "--run-dir", "mk", "--emit-makefile", "-o", "tiny.mk"});
  ASSERT_EQ(emit.exit_code, 0) << emit.output;
  const auto made = run_program(box.dir(), {"make", "-f", "tiny.mk", "-j", "2"});
  ASSERT_EQ(made.exit_code, 0) << made.output;
  for (const auto* output : k_outputs) {
    const std::string name = output;
    if (name.substr(name.size() - 3) == ".h5") {
      const auto diff = run_program(box.dir(), {"h5diff", "--exclude-path", "/provenance", "gt/" + name, "mk/" + name});
      EXPECT_EQ(diff.exit_code, 0) << name << ":\n" << diff.output;
    } else {
      EXPECT_EQ(box.read("gt/" + name), box.read("mk/" + name)) << name;
    }
  }
  EXPECT_EQ(run_program(box.dir(), {"make", "-q", "-f", "tiny.mk"}).exit_code, 0) << "a second make would run";

  const auto before = stamps(box.path("mk"));
  box.write("tiny.yaml", manifest("0.001"));
  ASSERT_EQ(run_driver(box.dir(), {"tiny.yaml", "--run-dir", "mk", "--emit-makefile", "-o", "tiny.mk"}).exit_code, 0);
  const auto again = run_program(box.dir(), {"make", "-f", "tiny.mk", "-j", "2"});
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const auto after = stamps(box.path("mk"));
  for (const auto* output : k_outputs) {
    const bool downstream = std::string(output).rfind("triax", 0) == 0 || std::string(output).rfind("paraview", 0) == 0;
    EXPECT_EQ(before.at(output) != after.at(output), downstream) << output << "\n" << again.output;
  }
}

// gt-triax's optional records (key `records`) as the driver asks for them: what the stages
// reading each loading stage declare they read (gt-journal: journal, strong_crossings;
// gt-graph: snapshots; gt-report: none of them), in gt-triax's order; the manifest's own value
// wins; a loading stage nobody reads keeps the default (all). Read from the params.yaml files
// --emit-makefile writes, so nothing runs.
TEST(DriverRecords, EachLoadingStageRecordsWhatItsReadersRead) {
  Sandbox box;
  box.write("r.yaml",
            "pipeline: r\nrun_dir: run\nstages:\n"
            "  pack:\n    program: gt-pack\n    outputs: [packing.h5]\n    params: {count: 150, solid_fraction: 0.45}\n"
            "  compact:\n    program: gt-compact\n    inputs: [pack]\n    outputs: [compacted.h5]\n"
            "  read:\n    program: gt-triax\n    inputs: [compact]\n    outputs: [triax.h5]\n"
            "  given:\n    program: gt-triax\n    inputs: [compact]\n    outputs: [triax.h5]\n"
            "    params: {records: [journal]}\n"
            "  alone:\n    program: gt-triax\n    inputs: [compact]\n    outputs: [triax.h5]\n"
            "  reported:\n    program: gt-triax\n    inputs: [compact]\n    outputs: [triax.h5]\n"
            "  journal:\n    program: gt-journal\n    inputs: [read]\n    outputs: [journal.h5]\n"
            "  graph:\n    program: gt-graph\n    inputs: ['read[*]/triax.h5']\n    outputs: [graph.h5]\n"
            "  kinematics:\n    program: gt-kinematics\n    inputs: [given]\n    outputs: [kinematics.h5]\n"
            "  report:\n    program: gt-report\n    inputs: [compact, reported]\n    outputs: [index.html]\n");
  const auto emit = run_driver(box.dir(), {"r.yaml", "--emit-makefile", "-o", "r.mk"});
  ASSERT_EQ(emit.exit_code, 0) << emit.output;
  auto records = [&](const std::string& stage) {
    std::istringstream lines(box.read("run/" + stage + "/params.yaml"));
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("records: ", 0) == 0) return line.substr(9);
    return std::string("(none)");
  };
  EXPECT_EQ(records("read"), "[\"journal\", \"strong_crossings\", \"snapshots\"]");
  EXPECT_EQ(records("given"), "[\"journal\"]");
  EXPECT_EQ(records("alone"), "[\"journal\", \"strong_crossings\", \"tracks\", \"snapshots\"]");
  EXPECT_EQ(records("reported"), "[]");
}

}  // namespace
// Every manifest shipped in pipelines/ is one gt-run accepts with the real programs: its
// stages and inputs resolve and every parameter is one its program knows, of the right type
// and range (--dry-run asks each program's --check). A manifest a program change broke fails
// here, not in a user's first run.
TEST(ShippedManifests, PassTheDriversChecks) {
  std::size_t checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(GT_SOURCE_DIR) / "pipelines")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    Sandbox box;
    const auto result = run_driver(box.dir(), {entry.path().string(), "--run-dir", "run", "--dry-run"});
    EXPECT_EQ(result.exit_code, 0) << result.output;
    ++checked;
  }
  EXPECT_GE(checked, 4u);
}

}  // namespace graintrace::pipeline::test
