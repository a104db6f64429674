// gt-compare: several runs' measures.yaml (written by gt-report beside each report) side by
// side, with their mean, their scatter and the paper's value: the seed scatter of a study, or
// the branches of a sweep. Writes index.html and its Markdown twin index.md, atomically.
#include <spdlog/spdlog.h>

#include "graintrace/core/app.hpp"
#include "graintrace/core/error.hpp"
#include "graintrace/report/measures.hpp"
#include "graintrace/report/staged_folder.hpp"

using namespace graintrace;

int main(int argc, char** argv) {
  AppSpec spec;
  spec.name = "gt-compare";
  // None of a loading stage's optional records (gt-triax's key 'records'): it reads reports.
  spec.params.reads({});
  spec.summary = "Runs side by side: each report's measures.yaml, their mean and scatter, the paper's value "
                 "(-i report@seed=1/measures.yaml -i report@seed=2/measures.yaml ... -o compare/index.html)";
  spec.min_inputs = 1;
  spec.max_inputs = 1000;
  spec.params.string_list("labels", {},
                          "column title per input, in order (default: the folder holding each measures.yaml)");
  return run_app(argc, argv, spec, [](AppContext& context) {
    const auto& given = context.params.string_list("labels");
    if (!given.empty() && given.size() != context.inputs.size())
      throw bad_input("key 'labels': " + std::to_string(given.size()) + " labels for " +
                      std::to_string(context.inputs.size()) + " inputs");
    if (context.output.extension() != ".html")
      throw bad_input(context.output.string() + ": the output must be the comparison's index file, ending in .html");
    std::vector<report::MeasureSet> sets;
    std::vector<std::string> labels;
    for (std::size_t k = 0; k < context.inputs.size(); ++k) {
      sets.push_back(report::read_measures(context.inputs[k]));
      const auto folder = context.inputs[k].parent_path().filename().string();
      labels.push_back(!given.empty() ? given[k] : folder.empty() ? context.inputs[k].string() : folder);
    }
    const report::Document doc = report::compare_document(sets, labels, context.provenance.version);
    const auto parent = context.output.has_parent_path() ? context.output.parent_path() : std::filesystem::path(".");
    report::StagedFolder out(parent);
    std::filesystem::path markdown = context.output;
    markdown.replace_extension(".md");
    out.write_text(markdown.filename().string(), doc.markdown());
    out.write_text(context.output.filename().string(), doc.html());
    out.commit(context.output.filename().string());
    spdlog::info("wrote {} ({} runs)", context.output.string(), sets.size());
  });
}
