// Small statistics toolkit shared by the journal, kinematics and graph analyses: mean,
// median, standard deviation, a streaming (Welford) accumulator that merges in a fixed
// order, histograms on linear or logarithmic bins, mid-rank ranking of ties, and Pearson and
// Spearman correlation. Standard deviations are population values (divide by n) unless a
// function says otherwise; empty inputs give NaN, never an exception.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace graintrace::analysis {

/// Arithmetic mean; NaN for an empty sample.
[[nodiscard]] double mean(std::span<const double> values);
/// Median (mean of the two middle values for an even count); NaN for an empty sample.
[[nodiscard]] double median(std::span<const double> values);
/// Standard deviation with `ddof` degrees of freedom removed (0: population, 1: sample).
[[nodiscard]] double standard_deviation(std::span<const double> values, int ddof = 0);

/// Streaming mean and variance (Welford); `merge` combines partial sums (Chan et al. 1979).
class RunningStats {
 public:
  /// Adds one observation.
  void add(double value);
  /// Folds another accumulator into this one; merging in a fixed order gives fixed bits.
  void merge(const RunningStats& other);
  /// Number of observations.
  [[nodiscard]] std::size_t count() const { return count_; }
  /// Mean of the observations; NaN when empty.
  [[nodiscard]] double mean() const;
  /// Population variance (divide by n); NaN when empty.
  [[nodiscard]] double variance() const;
  /// Population standard deviation; NaN when empty.
  [[nodiscard]] double standard_deviation() const;
  /// Smallest observation; NaN when empty.
  [[nodiscard]] double min() const;
  /// Largest observation; NaN when empty.
  [[nodiscard]] double max() const;

 private:
  std::size_t count_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

/// Counts on fixed bin edges; bin k holds edges[k] <= x < edges[k+1] (the last bin also
/// holds x == edges.back()); values outside go to underflow / overflow, NaN to `invalid`.
class Histogram {
 public:
  /// Histogram on explicit, strictly increasing edges (at least two).
  explicit Histogram(std::vector<double> edges);
  /// `bins` equal bins on [lo, hi].
  [[nodiscard]] static Histogram linear(double lo, double hi, std::size_t bins);
  /// Logarithmic bins on [lo, hi] (0 < lo < hi), `bins_per_decade` per factor of ten,
  /// the last bin ending exactly at hi.
  [[nodiscard]] static Histogram logarithmic(double lo, double hi, std::size_t bins_per_decade);

  /// Adds one value with a weight.
  void add(double value, double weight = 1.0);
  /// Adds the counts of a histogram with identical edges.
  void merge(const Histogram& other);
  /// Bin edges, one more than bins.
  [[nodiscard]] const std::vector<double>& edges() const { return edges_; }
  /// Weighted count per bin.
  [[nodiscard]] const std::vector<double>& counts() const { return counts_; }
  /// Weight of values below the first edge.
  [[nodiscard]] double underflow() const { return underflow_; }
  /// Weight of values above the last edge.
  [[nodiscard]] double overflow() const { return overflow_; }
  /// Weight of NaN values.
  [[nodiscard]] double invalid() const { return invalid_; }
  /// Total weight, including under/overflow and invalid.
  [[nodiscard]] double total() const;
  /// Probability density per bin: count / (total weight × bin width), so that the density
  /// integrates to the fraction of values inside the edges.
  [[nodiscard]] std::vector<double> density() const;

 private:
  std::vector<double> edges_;
  std::vector<double> counts_;
  double underflow_ = 0.0;
  double overflow_ = 0.0;
  double invalid_ = 0.0;
};

/// Ranks 1..n in ascending order, ties given the mean of the ranks they span (mid-ranks).
[[nodiscard]] std::vector<double> mid_ranks(std::span<const double> values);
/// Pearson correlation; NaN when n < 2 or a variance is zero; bad_input when sizes differ.
[[nodiscard]] double pearson(std::span<const double> x, std::span<const double> y);
/// Spearman's rank correlation ρ: Pearson correlation of the mid-ranks (exact with ties).
[[nodiscard]] double spearman(std::span<const double> x, std::span<const double> y);

}  // namespace graintrace::analysis
