// Manifest validation through the real gt-run: each broken manifest must be refused before
// anything runs, with exit code 2 and one line giving manifest.yaml:line:column and the key.
#include <gtest/gtest.h>

#include "driver_harness.hpp"

namespace graintrace::pipeline::test {
namespace {

/// Runs gt-run on `manifest` and checks the refusal: exit 2, a line holding `location` and
/// every fragment, and no run folder created.
void expect_refused(const std::string& manifest, const std::string& location, const std::vector<std::string>& fragments) {
  Sandbox box;
  box.write("manifest.yaml", manifest);
  const auto result = run_driver(box.dir(), {"manifest.yaml"});
  EXPECT_EQ(result.exit_code, 2) << result.output;
  const std::string line = line_with(result.output, "manifest.yaml:" + location + ":");
  ASSERT_FALSE(line.empty()) << "no error at manifest.yaml:" << location << " in:\n" << result.output;
  for (const auto& fragment : fragments) EXPECT_NE(line.find(fragment), std::string::npos) << line;
  EXPECT_FALSE(std::filesystem::exists(box.path("run"))) << "something ran";
}

const std::string k_header = "pipeline: t\nrun_dir: run\nstages:\n";

TEST(ManifestErrors, MalformedYaml) {
  expect_refused(k_header + "  a: {program: gt-fake-stage, outputs: [a.txt]\n", "5:1", {"malformed YAML"});
}

TEST(ManifestErrors, RunDirLeavingTheTree) {
  expect_refused("pipeline: t\nrun_dir: ../../x\nstages:\n  a: {program: gt-fake-stage, outputs: [a.txt]}\n", "2:10",
                 {"run_dir", "leaves the manifest's tree"});
}

TEST(ManifestErrors, ParameterOutsideItsRange) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n    params: {sleep_ms: -1}\n",
                 "7:24", {"stages.a.params", "sleep_ms", "must not be negative"});
}

TEST(ManifestErrors, EmptyFile) { expect_refused("", "1:1", {"manifest is empty"}); }

TEST(ManifestErrors, CommentsOnlyIsEmpty) { expect_refused("# nothing here\n\n", "1:1", {"manifest is empty"}); }

TEST(ManifestErrors, BinaryFile) {
  expect_refused(std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), "1:5", {"binary"});
}

TEST(ManifestErrors, UnknownTopLevelKey) {
  expect_refused("pipeline: t\nstagess: {}\n", "2:1", {"stagess", "unknown key"});
}

TEST(ManifestErrors, UnknownStageKey) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n    prams: {value: 1}\n", "7:5",
                 {"stages.a.prams", "unknown key"});
}

TEST(ManifestErrors, WrongType) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    outputs: a.txt\n", "6:14",
                 {"stages.a.outputs", "expected a list"});
}

TEST(ManifestErrors, MissingRequiredKey) {
  expect_refused(k_header + "  a:\n    outputs: [a.txt]\n", "4:3", {"stages.a", "missing key 'program'"});
}

TEST(ManifestErrors, DuplicateKey) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n    outputs: [b.txt]\n", "7:5",
                 {"stages.a.outputs", "duplicate key"});
}

TEST(ManifestErrors, UnknownStageReference) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    inputs: [pack]\n    outputs: [a.txt]\n", "6:14",
                 {"stages.a.inputs", "unknown stage 'pack'"});
}

TEST(ManifestErrors, UnknownOutputReference) {
  expect_refused(k_header +
                     "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n"
                     "  b:\n    program: gt-fake-stage\n    inputs: [a/other.txt]\n    outputs: [b.txt]\n",
                 "9:14", {"stages.b.inputs", "no output 'other.txt'"});
}

TEST(ManifestErrors, MissingOutsideFile) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    inputs: [file:nowhere.txt]\n    outputs: [a.txt]\n",
                 "6:14", {"stages.a.inputs", "nowhere.txt", "does not exist"});
}

TEST(ManifestErrors, Cycle) {
  expect_refused(k_header +
                     "  a:\n    program: gt-fake-stage\n    inputs: [b]\n    outputs: [a.txt]\n"
                     "  b:\n    program: gt-fake-stage\n    inputs: [a]\n    outputs: [b.txt]\n",
                 "10:14", {"stages.b.inputs", "cycle: a -> b -> a"});
}

TEST(ManifestErrors, MissingProgram) {
  expect_refused(k_header + "  a:\n    program: gt-no-such-program\n    outputs: [a.txt]\n", "5:14",
                 {"stages.a.program", "'gt-no-such-program' not found"});
}

TEST(ManifestErrors, UnknownParamKey) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n    params: {valu: 1}\n", "7:14",
                 {"stages.a.params.valu", "unknown parameter of gt-fake-stage"});
}

TEST(ManifestErrors, WrongParamType) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n    params: {sleep_ms: fast}\n",
                 "7:24", {"stages.a.params", "'sleep_ms'", "expected an integer"});
}

TEST(ManifestErrors, WrongSweepValueType) {
  expect_refused(k_header + "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n    sweep: {value: [0.1, high]}\n",
                 "7:26", {"stages.a.sweep", "'value'", "expected a real number"});
}

TEST(ManifestErrors, VariantsNameAStageAndADeclaredParameterOfTheRightType) {
  const std::string a = k_header + "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n    sweep: {sleep_ms: [1]}\n";
  expect_refused(a + "variants:\n  - {z.value: [1]}\n", "9:6", {"variants[0].z.value", "unknown stage 'z'"});
  expect_refused(a + "variants:\n  - {value: [1]}\n", "9:6", {"variants[0].value", "expected stage.key"});
  expect_refused(a + "variants:\n  - {a.valu: [1]}\n", "9:6", {"variants[0].a.valu", "unknown parameter of gt-fake-stage"});
  expect_refused(a + "variants:\n  - {a.value: [high]}\n", "9:16", {"variants[0].a", "'value'", "expected a real number"});
  expect_refused(a + "variants:\n  - {a.sleep_ms: [2]}\n", "9:6", {"variants[0].a.sleep_ms", "also swept by stage a"});
  expect_refused(a + "variants: {a.value: [1]}\n", "8:11", {"variants", "expected a non-empty list"});
}

TEST(ManifestErrors, EveryErrorIsReported) {
  Sandbox box;
  box.write("manifest.yaml", k_header + "  a:\n    program: gt-fake-stage\n    outputs: [a.txt]\n"
                                        "    params: {valu: 1, fail: maybe}\n");
  const auto result = run_driver(box.dir(), {"manifest.yaml"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(line_with(result.output, "manifest.yaml:7:14: stages.a.params.valu").empty()) << result.output;
  EXPECT_FALSE(line_with(result.output, "manifest.yaml:7:29: stages.a.params: key 'fail'").empty()) << result.output;
}

}  // namespace
}  // namespace graintrace::pipeline::test
