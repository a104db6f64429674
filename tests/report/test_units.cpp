// libs/report in memory: the quasi-static measures and the friction angle on hand-made series
// (values worked out in the comments), the paper table, rendering and escaping.
#include <gtest/gtest.h>

#include <cmath>

#include "graintrace/report/document.hpp"
#include "graintrace/report/figure.hpp"
#include "graintrace/report/loading.hpp"
#include "graintrace/report/paper_reference.hpp"
#include "xml_lite.hpp"

using namespace graintrace;
using namespace graintrace::report;

namespace {

LoadingSeries series_of(const std::vector<double>& axial, const std::vector<double>& kinetic,
                        const std::vector<double>& friction) {
  LoadingSeries s;
  for (std::size_t k = 0; k < axial.size(); ++k) {
    s.step.push_back(static_cast<std::int64_t>(k));
    s.time.push_back(static_cast<double>(k));
    s.strain.push_back({-axial[k], 0.3 * axial[k], 0.3 * axial[k]});
    s.stress.push_back({100e3, 100e3, 100e3, 0, 0, 0});
    s.pressure.push_back(100e3);
    s.deviator_stress.push_back(0);
    s.void_ratio.push_back(0.6);
    s.coordination.push_back(4);
    s.contact_count.push_back(10);
    s.kinetic_energy.push_back(kinetic[k]);
    s.elastic_energy.push_back(10.0);
    s.friction_work.push_back(friction[k]);
    s.unbalanced_force_ratio.push_back(0.01 * static_cast<double>(k));
    s.inertial_number.push_back(1e-5 * static_cast<double>(k % 3));
  }
  return s;
}

}  // namespace

TEST(FrictionAngle, TriaxialStressClosedForm) {
  // sigma1 = 300 kPa, sigma3 = 100 kPa: sin(phi) = 200/400, phi = 30 degrees.
  EXPECT_NEAR(friction_angle_deg({300e3, 100e3, 100e3, 0, 0, 0}), 30.0, 1e-12);
  // Principal stresses of a sheared tensor: [[200, 100], [100, 200]] kPa in 1-2 gives 300 and 100; 33 = 150.
  EXPECT_NEAR(friction_angle_deg({200e3, 200e3, 150e3, 100e3, 0, 0}), 30.0, 1e-9);
  EXPECT_TRUE(std::isnan(friction_angle_deg({0, 0, 0, 0, 0, 0})));
}

TEST(QuasiStatic, WindowedKineticOverFrictionWork) {
  // s = 0 .. 0.02 in steps of 0.005; friction work 1000 s J, so 10 J per 1 % window. The
  // largest kinetic energy inside a window is 0.05 J (at s = 0.01, inside [0, 0.01],
  // [0.005, 0.015] and [0.01, 0.02]): ratio 0.005.
  const auto s = series_of({0, 0.005, 0.01, 0.015, 0.02}, {0.01, 0.02, 0.05, 0.01, 0.01}, {0, 5, 10, 15, 20});
  const QuasiStatic q = quasi_static(s, 0.01);
  EXPECT_FALSE(q.window_scaled);
  EXPECT_NEAR(q.kinetic_over_friction_window.value, 0.005, 1e-12);
  EXPECT_NEAR(q.kinetic_over_elastic.value, 0.005, 1e-12);  // 0.05 / 10
  EXPECT_NEAR(q.kinetic_over_elastic.axial, 0.01, 1e-12);
  EXPECT_NEAR(q.inertial_number.value, 2e-5, 1e-18);
  EXPECT_NEAR(q.unbalanced_mean, 0.02, 1e-12);  // mean of 0, .01, .02, .03, .04
  EXPECT_NEAR(q.unbalanced_max.value, 0.04, 1e-12);
}

TEST(QuasiStatic, ShortLoadingIsScaledToTheWindow) {
  // 0.4 % of strain, 2 J of friction work: 5 J per 1 %; largest kinetic 0.02 J -> 0.004.
  const auto s = series_of({0, 0.002, 0.004}, {0.01, 0.02, 0.01}, {0, 1, 2});
  const QuasiStatic q = quasi_static(s, 0.01);
  EXPECT_TRUE(q.window_scaled);
  EXPECT_NEAR(q.kinetic_over_friction_window.value, 0.004, 1e-12);
}

TEST(QuasiStatic, InterpolatesTheWindowStart) {
  // Samples at s = 0, 0.006, 0.012: the window ending at 0.012 starts at 0.002, where the
  // friction work (linear, 1000 s) is 2 J; work in the window 12 - 2 = 10 J; kinetic max 0.03.
  const auto s = series_of({0, 0.006, 0.012}, {0.5, 0.03, 0.02}, {0, 6, 12});
  const QuasiStatic q = quasi_static(s, 0.01);
  EXPECT_NEAR(q.kinetic_over_friction_window.value, 0.003, 1e-12);
}

TEST(PaperReference, ValuesAndLookup) {
  EXPECT_DOUBLE_EQ(paper::value("fig3.peak_friction_angle.spheres").value, 22.7);
  EXPECT_DOUBLE_EQ(paper::value("table1.large.roll.spheres").value, 39.4);
  EXPECT_DOUBLE_EQ(paper::value("table2.contacts.separation_rate").value, 548);
  EXPECT_DOUBLE_EQ(paper::value("dem.inertial_number").value, 3e-4);
  EXPECT_THROW((void)paper::value("no.such.value"), std::out_of_range);
  for (const auto& v : paper::k_values) {  // ids unique, every row located in the .tex
    EXPECT_GT(v.tex_line, 0) << v.id;
    int same = 0;
    for (const auto& w : paper::k_values) same += v.id == w.id ? 1 : 0;
    EXPECT_EQ(same, 1) << v.id;
  }
}

TEST(Document, HtmlIsWellFormedAndEscaped) {
  Document d;
  d.title = "a <b> & c";
  d.sections.push_back({"one", "One \"quoted\"", {Paragraph{"x < y & z"}, NotAvailable{"Table 2", "journal.h5 missing"},
                                                 Table{"cap", {"k", "paper"}, {{"a|b", "1"}}, {false, true}, "note"},
                                                 FigureBlock{"fig", "caption", false, "no gnuplot"}}});
  const std::string html = d.html();
  EXPECT_NE(html.find("x &lt; y &amp; z"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"paper\">1</td>"), std::string::npos);
  // The body parses as XML (the page is XHTML-compatible apart from the DOCTYPE).
  EXPECT_NO_THROW(xml::Parser(html.substr(html.find("<html"))).parse());
  const std::string md = d.markdown();
  EXPECT_NE(md.find("| a\\|b | 1 |"), std::string::npos);
  EXPECT_NE(md.find("**Table 2: not available** — journal.h5 missing"), std::string::npos);
  EXPECT_NE(md.find("[data (CSV)](figures/fig.csv)"), std::string::npos);
}

TEST(Document, NumberFormatting) {
  EXPECT_EQ(format_number(22.7123, 3), "22.7");
  EXPECT_EQ(format_number(std::nan(""), 3), "n/a");
  EXPECT_EQ(format_percent(0.0123, 3), "1.23 %");
  EXPECT_EQ(format_number(3e-4, 3), "0.0003");
  EXPECT_EQ(format_number(100e3, 4), "100000");   // not "1e+05"
  EXPECT_EQ(format_number(123456.0, 3), "123000");
  EXPECT_EQ(format_number(598.25, 4), "598.2");
  EXPECT_EQ(format_number(611.0, 4), "611");
  EXPECT_EQ(format_number(-0.0, 3), "0");
  EXPECT_EQ(format_number(2.9e10, 3), "2.9e+10");
}

TEST(Figure, CsvAndScript) {
  FigureSpec f{"f", "t", "x", "y", "x", "y", true, false, {{"a,b", {0.0, 1.0, 10.0}, {1.0, 2.0, std::nan("")}}}};
  EXPECT_EQ(f.csv(), "series,x,y\n\"a,b\",0.0,1.0\n\"a,b\",1.0,2.0\n\"a,b\",10.0,nan\n");
  EXPECT_EQ(f.drawable_points(), 1u);  // x = 0 is off a log axis, y = NaN is not drawable
  f.series[0].x[0] = 0.1;  // shortest round-trip text, not 0.10000000000000001
  EXPECT_EQ(f.csv().substr(0, 21), "series,x,y\n\"a,b\",0.1,");
  const std::string script = f.gnuplot_script("/tmp/o'k.svg", "/tmp/o.png");
  EXPECT_NE(script.find("'/tmp/o''k.svg'"), std::string::npos);
  EXPECT_NE(script.find("set logscale x"), std::string::npos);
}

TEST(Figure, MissingProgramIsReported) {
  const Plotter p("gnuplot-that-does-not-exist");
  EXPECT_FALSE(p.available());
  EXPECT_NE(p.why_unavailable().find("not found"), std::string::npos);
}
