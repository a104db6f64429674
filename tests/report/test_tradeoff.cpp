// The speed-accuracy trade (libs/report/tradeoff, gt-tradeoff) on hand-made measure sets: the
// branch folder names parsed, the noise floor as the RMS of the seeds' differences from the
// reference, curve RMS differences, the finest setting of an axis, the recommendation, and bad
// inputs refused with nothing written. Every expected number is worked out by hand below.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "graintrace/core/error.hpp"
#include "graintrace/report/measures.hpp"
#include "graintrace/report/tradeoff.hpp"
#include "report_fixture.hpp"

using namespace graintrace;
using namespace graintrace::report_test;

namespace {

bool contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

/// A branch: its cost, peak angle and a q/p curve of two samples (0.005, 0.01).
report::MeasureSet set(double cost, double angle, double q1, double q2) {
  report::MeasureSet s;
  s.shape = "spheres";
  s.measures = {{"cost.triax.cpu_seconds", "", "s", cost, ""},
                {"fig3.peak_friction_angle", "", "deg", angle, ""},
                {"curve.stress_ratio.at_0.005", "", "1", q1, ""},
                {"curve.stress_ratio.at_0.01", "", "1", q2, ""}};
  return s;
}

report::TradeRun run(const std::string& folder, report::MeasureSet s) {
  report::TradeRun r;
  s.source = folder + "/measures.yaml";
  r.measures = std::move(s);
  r.settings = report::branch_settings(folder);
  r.name = r.settings.empty() ? "reference" : folder.substr(folder.find('@') + 1);
  return r;
}

/// Reference (I 3e-4, cost 100), seeds 2 and 3, and the axis inertial_number: 1e-2 (cost 10,
/// far), 1e-3 (cost 40, close), 1e-4 (cost 300, the finest by cost).
std::vector<report::TradeRun> study_runs() {
  report::MeasureSet reference = set(100, 22.0, 0.50, 0.70);
  // The reference's parameters as gt-report copies them from its inputs' provenance: the
  // loading's I is shown beside "reference"; the compaction's other parameters are not.
  reference.parameters = {{"compacted", "inertial_number: 9.9\nfriction: 0.6\n"}, {"triax", "inertial_number: 3.0e-4\n"}};
  return {run("report", reference),
          run("report@seed=2", set(110, 22.3, 0.52, 0.70)),
          run("report@seed=3", set(90, 21.6, 0.50, 0.74)),
          run("report@inertial_number=1e-2", set(10, 25.0, 0.60, 0.90)),
          run("report@inertial_number=1e-3", set(40, 22.1, 0.51, 0.71)),
          run("report@inertial_number=1e-4", set(300, 21.9, 0.50, 0.70))};
}

std::string markdown_of(const report::TradeStudy& study) { return study.document.markdown(); }

}  // namespace

TEST(TradeOff, BranchFolderNamesGiveTheSettings) {
  using S = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(report::branch_settings("report"), S{});
  EXPECT_EQ(report::branch_settings("report@inertial_number=1e-3"), (S{{"inertial_number", "1e-3"}}));
  EXPECT_EQ(report::branch_settings("report@a=1,b=x"), (S{{"a", "1"}, {"b", "x"}}));
  // A list value keeps its commas (the driver writes "[0, 0.01]" as "_0,_0.01_").
  EXPECT_EQ(report::branch_settings("report@snapshot_strains=_0.0,_0.01_,seed=2"),
            (S{{"snapshot_strains", "_0.0,_0.01_"}, {"seed", "2"}}));
  EXPECT_THROW((void)report::branch_settings("report@=3"), Error);
  EXPECT_THROW((void)report::branch_settings("report@seed"), Error);
}

TEST(TradeOff, EachSettingAgainstTheFinestWithTheSeedsAsTheNoiseFloor) {
  const auto study = report::tradeoff_study(study_runs(), {}, "test");
  const std::string md = markdown_of(study);
  // Noise floor of the peak angle: seeds differ from the reference by +0.3 and -0.4:
  // RMS = sqrt((0.09 + 0.16) / 2) = 0.35355.
  EXPECT_TRUE(contains(md, "| peak friction angle φ | deg | 22 | 0.3 | -0.4 | 0.354 |")) << md;
  // The q/p curve: seed 2 differs by (0.02, 0) -> RMS 0.014142; seed 3 by (0, 0.04) -> 0.028284;
  // their RMS: sqrt((2e-4 + 8e-4) / 2) = 0.022361.
  EXPECT_TRUE(contains(md, "| 0.0141 | 0.0283 | 0.0224 |")) << md;
  // The finest of the axis is 1e-4 (most expensive). 1e-3: Δφ +0.2 (within 0.354), curve RMS
  // sqrt((0.01^2 + 0.01^2)/2) = 0.01 (within 0.0224); 1e-2: Δφ +3.1 (outside).
  EXPECT_TRUE(contains(md, "inertial_number=1e-4 (finest)")) << md;
  EXPECT_TRUE(contains(md, "Δ +3.1 (OUTSIDE)")) << md;
  EXPECT_TRUE(contains(md, "Δ +0.2 (within)")) << md;
  EXPECT_TRUE(contains(md, "RMS 0.01 (within)")) << md;
  // Recommendation: 1e-3 at 300 / 40 = 7.5x less; the cheapest (1e-2, 30x) leaves 2 outside.
  EXPECT_TRUE(contains(md, "inertial_number: inertial_number=1e-3 costs 7.5× less than inertial_number=1e-4 and moves "
                           "peak φ by +0.2° (within scatter); all 2 measures compared are within the seed scatter. "
                           "Recommended. The cheapest, inertial_number=1e-2 (30× less), moves peak φ by +3.1° (outside "
                           "scatter) and leaves 2 measure(s) outside the scatter."))
      << md;
  // One Pareto figure per quantity compared, with the seed scatter as a line.
  ASSERT_EQ(study.figures.size(), 2U);
  EXPECT_EQ(study.figures[0].id, "pareto_curve_stress_ratio");
  EXPECT_EQ(study.figures[1].series.back().title, "seed scatter");
  EXPECT_NEAR(study.figures[1].series.back().y[0], std::sqrt(0.125), 1e-12);
}

TEST(TradeOff, TheManifestCanNameTheFinestSetting) {
  report::TradeOptions options;
  options.finest = {"inertial_number=reference"};
  const std::string md = markdown_of(report::tradeoff_study(study_runs(), options, "test"));
  EXPECT_TRUE(contains(md, "every setting against reference (inertial_number=3.0e-4)")) << md;
  EXPECT_TRUE(contains(md, "| reference (inertial_number=3.0e-4) (finest) |")) << md;
  options.finest = {"inertial_number=5e-4"};
  EXPECT_THROW((void)report::tradeoff_study(study_runs(), options, "test"), Error);
}

TEST(TradeOff, WithoutSeedsNothingIsCalledNoise) {
  auto runs = study_runs();
  runs.erase(runs.begin() + 1, runs.begin() + 3);
  const std::string md = markdown_of(report::tradeoff_study(runs, {}, "test"));
  EXPECT_TRUE(contains(md, "nothing says which differences are noise")) << md;
  EXPECT_TRUE(contains(md, "with no seed scatter nothing says whether that is noise")) << md;
  EXPECT_FALSE(contains(md, "(within)"));
}

TEST(TradeOff, RefusesStudiesWithoutOneReferenceOrACost) {
  auto two = study_runs();
  two.push_back(run("other", set(1, 1, 1, 1)));
  EXPECT_THROW((void)report::tradeoff_study(two, {}, "test"), Error);
  auto none = study_runs();
  none.erase(none.begin());
  EXPECT_THROW((void)report::tradeoff_study(none, {}, "test"), Error);
  auto costless = study_runs();
  costless[3].measures.measures.erase(costless[3].measures.measures.begin());
  try {
    (void)report::tradeoff_study(costless, {}, "test");
    FAIL() << "a run without its cost was accepted";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "report@inertial_number=1e-2/measures.yaml: key 'cost.triax.cpu_seconds'")) << e.what();
  }
}

TEST(GtTradeoff, WritesTheStudyFromReportFoldersAndRefusesBadInput) {
  const auto runs = study_runs();
  std::string args;
  for (const auto& r : runs) {
    const std::string folder = "study/" + r.measures.source.substr(0, r.measures.source.find('/'));
    std::filesystem::create_directories(scratch(folder));
    std::ofstream(scratch(folder + "/measures.yaml")) << report::measures_yaml(r.measures);
    std::ofstream(scratch(folder + "/index.html")) << "<html></html>\n";
    args += " -i " + folder + "/index.html";
  }
  const auto ok = run_program("gt-tradeoff" + args + " -o study/tradeoff/index.html --set gnuplot=none");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const std::string md = read_text(scratch("study/tradeoff/index.md"));
  EXPECT_TRUE(contains(md, "Recommended.")) << md;
  EXPECT_TRUE(std::filesystem::is_regular_file(scratch("study/tradeoff/index.html")));
  EXPECT_TRUE(std::filesystem::is_regular_file(scratch("study/tradeoff/figures/pareto_fig3_peak_friction_angle.csv")));
  // A damaged measures.yaml: exit 2, the file named, the study left as it was.
  std::ofstream(scratch("study/report@seed=2/measures.yaml")) << "schema: graintrace.measures\nversion: 1\nmeasures: 3\n";
  const auto bad = run_program("gt-tradeoff" + args + " -o study/tradeoff/index.html --set gnuplot=none");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(contains(bad.err, "report@seed=2/measures.yaml")) << bad.err;
  EXPECT_EQ(read_text(scratch("study/tradeoff/index.md")), md);
}
