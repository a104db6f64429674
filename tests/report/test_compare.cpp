// gt-compare on hand-made measures.yaml files: mean and sample standard deviation worked out
// by hand, the paper's bound judged over every run, labels, and bad inputs refused with the
// file and key named and nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "graintrace/core/error.hpp"
#include "graintrace/report/measures.hpp"
#include "report_fixture.hpp"

using namespace graintrace;
using namespace graintrace::report_test;

namespace {

bool contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

void write_set(const std::string& relative, double angle, double inertial, double extra) {
  report::MeasureSet set;
  set.shape = "spheres";
  set.inputs = {{"triax", std::string(64, 'a')}};
  set.measures = {{"fig3.peak_friction_angle", "peak friction angle φ", "deg", angle, "fig3.peak_friction_angle.spheres"},
                  {"quasi_static.max_inertial_number", "max inertial number I", "1", inertial, "dem.inertial_number"},
                  {"fig3.peak_strain", "−ε11 at the peak", "1", extra, ""}};
  std::filesystem::create_directories(scratch(relative).parent_path());
  std::ofstream(scratch(relative)) << report::measures_yaml(set);
}

void write_text(const std::string& relative, const std::string& text) {
  std::filesystem::create_directories(scratch(relative).parent_path());
  std::ofstream(scratch(relative)) << text;
}

}  // namespace

TEST(Measures, YamlRoundTripKeepsEveryBitAndNaN) {
  report::MeasureSet set;
  set.shape = "clusters";
  set.inputs = {{"journal", "ff"}};
  set.parameters = {{"journal", "collision_filter: true\nrate_edges: [0.0, 0.01]\n"}};
  set.measures = {{"a", "first", "1", 0.1 + 0.2, ""}, {"b", "second", "deg", std::nan(""), "fig3.peak_friction_angle.clusters"}};
  write_text("round/measures.yaml", report::measures_yaml(set));
  const report::MeasureSet back = report::read_measures(scratch("round/measures.yaml"));
  ASSERT_EQ(back.measures.size(), 2U);
  EXPECT_EQ(back.measures[0].value, 0.1 + 0.2);  // 17 significant digits: the same double
  EXPECT_TRUE(std::isnan(back.measures[1].value));
  EXPECT_EQ(back.measures[1].paper, "fig3.peak_friction_angle.clusters");
  EXPECT_EQ(back.shape, "clusters");
  EXPECT_EQ(back.inputs, set.inputs);
  EXPECT_EQ(back.parameters, set.parameters);
  EXPECT_EQ(back.parameter("collision_filter"), "true");
  EXPECT_EQ(back.parameter("rate_edges"), "[0.0, 0.01]");
  EXPECT_EQ(back.parameter("absent"), "");
}

TEST(GtCompare, MeanScatterAndBoundsOverTheRuns) {
  write_set("report@seed=1/measures.yaml", 22.0, 2.0e-4, 0.03);
  write_set("report@seed=2/measures.yaml", 24.0, 3.5e-4, 0.05);
  const auto r = run_program(
      "gt-compare -i report@seed=1/measures.yaml -i report@seed=2/measures.yaml -o compare/index.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_text(scratch("compare/index.md"));
  // Mean 23, sample std sqrt(((22 - 23)^2 + (24 - 23)^2) / 1) = 1.414; 23 / 22.7 = 1.013.
  EXPECT_TRUE(contains(md, "| peak friction angle φ | fig3.peak_friction_angle | deg | 22 | 24 | 2 | 23 | 1.41 | 22.7 | 1.01 | — |"))
      << md;
  // A bound: one run above it fails the row.
  EXPECT_TRUE(contains(md, "| 2 | 0.000275 | 0.000106 | < 0.0003 | — | NO |")) << md;
  EXPECT_TRUE(contains(md, "| report@seed=1 | report@seed=2 |"));  // columns named by their folders
  EXPECT_TRUE(std::filesystem::is_regular_file(scratch("compare/index.html")));
  // One run: no scatter, and labels given by hand.
  const auto one = run_program("gt-compare -i report@seed=1/measures.yaml -o one/index.html --set 'labels=[first]'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::string md1 = read_text(scratch("one/index.md"));
  EXPECT_TRUE(contains(md1, "| first |")) << md1;
  EXPECT_TRUE(contains(md1, "— (one run)"));
}

// A bound is judged over the runs that give the value: a run without it is counted, not failed.
TEST(GtCompare, ABoundIsJudgedOverTheRunsThatGiveTheValue) {
  write_set("partial@seed=1/measures.yaml", 22.0, 2.0e-4, 0.03);
  report::MeasureSet without;
  without.shape = "spheres";
  without.measures = {{"fig3.peak_friction_angle", "peak friction angle φ", "deg", 23.0, "fig3.peak_friction_angle.spheres"}};
  write_text("partial@seed=2/measures.yaml", report::measures_yaml(without));
  const auto r = run_program(
      "gt-compare -i partial@seed=1/measures.yaml -i partial@seed=2/measures.yaml -o partial/index.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_text(scratch("partial/index.md"));
  EXPECT_TRUE(contains(md, "| 0.0002 | — | 1 | 0.0002 | — (one run) | < 0.0003 | — | yes (the 1 of 2 runs that give it) |")) << md;
}

// The paper's two assemblies side by side: two sphere runs and one cluster run. Each shape
// is compared with its own column of the paper (the sphere rows with table2.spheres.*, the
// cluster rows with table2.contacts.*), and the shapes' means stand beside each other.
TEST(GtCompare, SpheresAndClustersEachAgainstTheirOwnPaperColumn) {
  write_set("s1/measures.yaml", 22.0, 2.0e-4, 0.03);
  write_set("s2/measures.yaml", 24.0, 2.5e-4, 0.05);
  report::MeasureSet clusters;
  clusters.shape = "clusters";
  clusters.inputs = {{"triax", std::string(64, 'b')}};
  clusters.measures = {{"fig3.peak_friction_angle", "peak friction angle φ", "deg", 35.0, "fig3.peak_friction_angle.clusters"},
                       {"table2.neighbours.creation_rate", "neighbours, creation rate", "1", 400.0,
                        "table2.neighbours.creation_rate"}};
  write_text("c1/measures.yaml", report::measures_yaml(clusters));
  const auto r = run_program("gt-compare -i s1/measures.yaml -i c1/measures.yaml -i s2/measures.yaml -o mixed/index.html");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_text(scratch("mixed/index.md"));
  // Side by side: spheres' mean 23 beside the paper's 22.7, clusters' 35 beside 36.4; a key
  // only the clusters give has no sphere value.
  EXPECT_TRUE(contains(md, "| ours: spheres (mean of 2) | paper: spheres | ours: clusters (mean of 1) | paper: clusters |")) << md;
  EXPECT_TRUE(contains(md, "| peak friction angle φ | fig3.peak_friction_angle | deg | 23 | 22.7 | 35 | 36.4 |")) << md;
  EXPECT_TRUE(contains(md, "| table2.neighbours.creation_rate | 1 | — | — | 400 | 433 |")) << md;
  // Per shape: the sphere runs' scatter is theirs alone (sqrt(2) as above, not mixed with 35).
  EXPECT_TRUE(contains(md, "| s1 | s2 |")) << md;
  EXPECT_TRUE(contains(md, "| peak friction angle φ | fig3.peak_friction_angle | deg | 22 | 24 | 2 | 23 | 1.41 | 22.7 | 1.01 | — |"))
      << md;
  EXPECT_TRUE(contains(md, "| peak friction angle φ | fig3.peak_friction_angle | deg | 35 | 1 | 35 | — (one run) | 36.4 | 0.962 | — |"))
      << md;
}

TEST(GtCompare, BadInputNamesFileAndKeyAndWritesNothing) {
  write_set("good/measures.yaml", 22.0, 2e-4, 0.03);
  struct Case {
    const char* name;
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"malformed", "schema: [graintrace.measures\n", "malformed YAML"},
      {"schema", "schema: graintrace.journal\nversion: 1\nmeasures: []\n", "key 'schema': expected graintrace.measures"},
      {"unknown", "schema: graintrace.measures\nversion: 1\nmeasures: []\ncolour: red\n", "unknown key 'colour'"},
      {"value", "schema: graintrace.measures\nversion: 1\nmeasures:\n  - {key: a, value: twelve}\n",
       "key 'measures[0].value': expected a number, found 'twelve'"},
      {"twice", "schema: graintrace.measures\nversion: 1\nmeasures:\n  - {key: a, value: 1}\n  - {key: a, value: 2}\n",
       "'a' is listed twice"},
      {"paper", "schema: graintrace.measures\nversion: 1\nmeasures:\n  - {key: a, value: 1, paper: table9.x}\n",
       "'table9.x' is not a row of the paper's values"},
      {"version", "schema: graintrace.measures\nversion: 7\nmeasures: []\n", "key 'version': expected 1"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    write_text(std::string(c.name) + "/measures.yaml", c.text);
    const auto r = run_program("gt-compare -i good/measures.yaml -i " + std::string(c.name) + "/measures.yaml -o out_" +
                               c.name + "/index.html");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(contains(r.err, std::string(c.name) + "/measures.yaml")) << r.err;
    EXPECT_TRUE(contains(r.err, c.expect)) << r.err;
    EXPECT_FALSE(std::filesystem::exists(scratch(std::string("out_") + c.name + "/index.html")));
  }
  const auto labels = run_program("gt-compare -i good/measures.yaml -o l/index.html --set 'labels=[a, b]'");
  EXPECT_EQ(labels.exit_code, 2);
  EXPECT_TRUE(contains(labels.err, "key 'labels': 2 labels for 1 inputs")) << labels.err;
}
