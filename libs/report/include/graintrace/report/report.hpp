// gt-report's library side: recognise the input files by their schema stamp, build the
// report (scene, parameters, quasi-static diagnostics, Fig. 3, Tables 1-2, Figs. 7-10 beside
// the paper's values) and write the report folder atomically: figures/<id>.{csv,svg,png},
// index.md, then index.html. A missing input makes its sections say "not available" and
// name the file and the stage that writes it.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "graintrace/core/app.hpp"
#include "graintrace/report/document.hpp"
#include "graintrace/report/figure.hpp"
#include "graintrace/report/measures.hpp"

namespace graintrace::report {

struct ReportOptions {
  std::string gnuplot = "gnuplot";  ///< program (PATH name or path); "none": tables only
  double strain_window = 0.01;      ///< window of the kinetic / friction-work measure
  std::size_t max_curves = 8;       ///< most snapshot pairs drawn per figure (spread evenly)
};

/// The report before it is written: the document, the figures it refers to and its numbers
/// under stable keys (measures.yaml).
struct BuiltReport {
  Document document;
  std::vector<FigureSpec> figures;
  MeasureSet measures;
};

/// Reads the inputs (any order, at most one per kind) and builds the report.
[[nodiscard]] BuiltReport build_report(const std::vector<std::filesystem::path>& inputs, const ReportOptions& options,
                                       const Provenance& provenance);

/// Writes `document` into the folder of `index_html`, atomically: figures/<id>.csv, .svg and
/// .png for each figure (drawn by `gnuplot`; a figure that cannot be drawn keeps its CSV and
/// says why), the Markdown twin (index.md), `extra_files` (name -> text), and index_html last.
void write_document(Document document, const std::vector<FigureSpec>& figures, const std::filesystem::path& index_html,
                    const std::string& gnuplot, const std::vector<std::pair<std::string, std::string>>& extra_files = {});

/// Builds and writes the report folder of `index_html` (its Markdown twin and measures.yaml
/// beside it).
void write_report(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& index_html,
                  const ReportOptions& options, const Provenance& provenance);

}  // namespace graintrace::report
