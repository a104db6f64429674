// Weighted median, the one statistic both the engine and the report need of a grading curve
// (the paper's D50 is by mass, as soil mechanics grades: the diameter below which half the
// mass lies).
#pragma once
#include <algorithm>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace graintrace {

/// The smallest value v with sum(weights of values <= v) >= half the total weight; NaN if empty.
[[nodiscard]] inline double weighted_median(const std::vector<double>& values, const std::vector<double>& weights) {
  std::vector<std::pair<double, double>> sorted;
  double total = 0.0;
  for (std::size_t k = 0; k < values.size() && k < weights.size(); ++k) {
    sorted.emplace_back(values[k], weights[k]);
    total += weights[k];
  }
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(sorted.begin(), sorted.end());
  double below = 0.0;
  for (const auto& [value, weight] : sorted) {
    below += weight;
    if (below >= 0.5 * total) return value;
  }
  return sorted.back().first;
}

}  // namespace graintrace
