// The speed-accuracy trade (gt-tradeoff): the measures.yaml of every branch of a one-setting-
// at-a-time study (a manifest's `variants:`, docs/manifest.md), each set against the finest
// setting of its axis, with the seed scatter as the noise floor, the cost of each setting, a
// Pareto figure per measure and a recommendation per axis. docs/tradeoff.md has the rules.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "graintrace/report/document.hpp"
#include "graintrace/report/figure.hpp"
#include "graintrace/report/measures.hpp"

namespace graintrace::report {

/// One branch of the study.
struct TradeRun {
  MeasureSet measures;
  /// What the branch changes about the reference, from the driver's branch folder name
  /// ("report@inputs.key=value,..."; docs/manifest.md): key -> value text; empty for the reference.
  std::vector<std::pair<std::string, std::string>> settings;
  std::string name;  ///< "inertial_number=1e-3", or "reference"
};

/// The settings a driver branch folder encodes: "<stage>@k1=v1,k2=v2" -> {(k1, v1), (k2, v2)};
/// a folder without '@' is the reference (no settings). bad_input for a malformed name.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> branch_settings(const std::string& folder);

struct TradeOptions {
  std::string cost_key = "cost.triax.cpu_seconds";  ///< the measure that is the branch's cost
  std::string seed_key = "seed";                     ///< a branch varying only this key is a seed
  /// Per axis, the setting the others are measured against ("key=value", or "key=reference";
  /// an axis of several keys is named by any of them); an axis not listed is measured against
  /// its most expensive setting.
  std::vector<std::string> finest;
};

/// The study's document and figures. bad_input when no or several inputs are the reference,
/// a finest entry names no branch, or a branch lacks the cost measure.
struct TradeStudy {
  Document document;
  std::vector<FigureSpec> figures;
};
[[nodiscard]] TradeStudy tradeoff_study(const std::vector<TradeRun>& runs, const TradeOptions& options,
                                        const std::string& version);

}  // namespace graintrace::report
