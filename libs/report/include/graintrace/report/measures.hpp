// The numbers a report computed, each under a stable key, written beside the report as
// measures.yaml (data_schema/measures.yaml) so that runs can be set side by side: seeds for
// the scatter, branches of a sweep for the speed-accuracy trade (gt-compare).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "graintrace/report/document.hpp"

namespace graintrace::report {

/// One computed number.
struct Measure {
  std::string key;    ///< stable, e.g. "fig3.peak_friction_angle"; unique within a report
  std::string label;  ///< what it is, in words
  std::string unit;   ///< "1" dimensionless, "deg", "Pa"
  double value;       ///< NaN where the inputs could not give it
  std::string paper;  ///< the paper's row it compares with (paper_reference.hpp id); "" none
};

/// A report's measures and what they were computed from.
struct MeasureSet {
  std::string source;  ///< the file read (set by read_measures), or the report folder
  std::string shape;   ///< "spheres", "clusters" or "" (unknown)
  std::vector<std::pair<std::string, std::string>> inputs;  ///< role -> SHA-256 of the report's inputs
  /// role -> the parameters its stage ran with (canonical YAML from its /provenance)
  std::vector<std::pair<std::string, std::string>> parameters;
  std::vector<Measure> measures;

  /// The value text of parameter `key`: the triax stage's, else the first other role's that
  /// has it ("" none).
  [[nodiscard]] std::string parameter(const std::string& key) const;
};

/// measures.yaml text (schema graintrace.measures, version 1).
[[nodiscard]] std::string measures_yaml(const MeasureSet& set);

/// Reads a measures.yaml; bad_input naming the file and key (line:column) for anything that
/// is not one: malformed YAML, another schema or version, an unknown or missing key, a value
/// that is not a number, a key listed twice, a paper id that paper_reference.hpp lacks.
[[nodiscard]] MeasureSet read_measures(const std::filesystem::path& path);

/// The comparison of several measure sets (one column each), with mean and scatter across
/// them and the paper's value: the document gt-compare writes.
[[nodiscard]] Document compare_document(const std::vector<MeasureSet>& sets, const std::vector<std::string>& labels,
                                        const std::string& version);

}  // namespace graintrace::report
