// gt-report: the study's report folder from any of triax.h5, journal.h5, kinematics.h5,
// graph.h5 and compacted.h5 (recognised by their schema stamp, in any order):
// index.html (self-contained), index.md and figures/*.{svg,png,csv}, written atomically.
#include <spdlog/spdlog.h>

#include "graintrace/core/app.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/report/report.hpp"

using namespace graintrace;

int main(int argc, char** argv) {
  const report::ReportOptions d;
  AppSpec spec;
  spec.name = "gt-report";
  // None of a loading stage's optional records (gt-triax's key 'records'): it reads /series, /quasi_static and the state of the loading file.
  spec.params.reads({});
  spec.summary = "Report (HTML + Markdown + figures) beside the paper's values "
                 "(-i triax.h5 [-i journal.h5] [-i kinematics.h5] [-i graph.h5] [-i compacted.h5] -o report/index.html)";
  spec.min_inputs = 1;
  spec.max_inputs = 6;
  spec.params.string("gnuplot", d.gnuplot, "gnuplot program (name on PATH or path); none: tables only")
      .real("strain_window", d.strain_window, "1", "axial-strain window of the kinetic / frictional-work measure (paper: 1 %)")
      .integer("max_curves", static_cast<std::int64_t>(d.max_curves), "", "most snapshot pairs drawn per figure");
  return run_app(argc, argv, spec, [](AppContext& context) {
    const Params& p = context.params;
    report::ReportOptions options;
    options.gnuplot = p.string("gnuplot");
    options.strain_window = p.real("strain_window");
    if (!(options.strain_window > 0)) throw bad_input("key 'strain_window': must be positive");
    if (p.integer("max_curves") < 1) throw bad_input("key 'max_curves': must be at least 1");
    options.max_curves = static_cast<std::size_t>(p.integer("max_curves"));
    if (context.output.extension() != ".html")
      throw bad_input(context.output.string() + ": the output must be the report's index file, ending in .html");
    report::write_report(context.inputs, context.output, options, context.provenance);
    spdlog::info("wrote {}", context.output.string());
  });
}
