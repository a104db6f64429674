// gt-tradeoff: the speed-accuracy trade of a one-setting-at-a-time study. Reads the
// measures.yaml of every branch of the study's report stage (a manifest's `variants:` and an
// input `report[*]/measures.yaml`, docs/manifest.md), sets each setting against the finest of
// its axis with the seeds' scatter as the noise floor, and writes index.html, its Markdown twin
// and a Pareto figure per measure, atomically (docs/tradeoff.md).
#include <spdlog/spdlog.h>

#include "graintrace/core/app.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/report/report.hpp"
#include "graintrace/report/tradeoff.hpp"

using namespace graintrace;

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-tradeoff";
  // None of a loading stage's optional records (gt-triax's key 'records'): it reads reports.
  spec.params.reads({});
  spec.summary = "The speed-accuracy trade of a study's branches: -i report/index.html -i "
                 "report@key=value/index.html ... (or their measures.yaml) -o tradeoff/index.html";
  spec.min_inputs = 2;
  spec.max_inputs = 10000;
  spec.params.string("cost_key", "cost.triax.cpu_seconds", "the measure that is each branch's cost")
      .string("seed_key", "seed", "a branch that varies only this key is a seed: the noise floor")
      .string_list("finest", {},
                   "per axis, the setting the others are measured against: key=value or key=reference "
                   "(default: the axis's most expensive setting)")
      .string("gnuplot", "gnuplot", "gnuplot program (name on PATH or path); none: tables only");
  return run_app(argc, argv, spec, [](AppContext& context) {
    if (context.output.extension() != ".html")
      throw bad_input(context.output.string() + ": the output must be the study's index file, ending in .html");
    std::vector<report::TradeRun> runs;
    for (const auto& input : context.inputs) {
      report::TradeRun run;
      // A report's index.html stands for the measures.yaml gt-report writes beside it (the
      // driver passes a stage's declared output: `inputs: ['report[*]']`).
      const auto file = input.extension() == ".html" ? input.parent_path() / "measures.yaml" : input;
      run.measures = report::read_measures(file);
      const std::string folder = std::filesystem::absolute(input).parent_path().filename().string();
      run.settings = report::branch_settings(folder);
      std::string name;
      for (const auto& [key, value] : run.settings) name += (name.empty() ? "" : ",") + key + "=" + value;
      run.name = name.empty() ? "reference" : name;
      runs.push_back(std::move(run));
    }
    report::TradeOptions options;
    options.cost_key = context.params.string("cost_key");
    options.seed_key = context.params.string("seed_key");
    options.finest = context.params.string_list("finest");
    report::TradeStudy study = report::tradeoff_study(runs, options, context.provenance.version);
    report::write_document(std::move(study.document), study.figures, context.output, context.params.string("gnuplot"));
    spdlog::info("wrote {} ({} runs, {} figures)", context.output.string(), runs.size(), study.figures.size());
  });
}
