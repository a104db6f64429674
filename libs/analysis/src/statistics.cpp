// Implementation of the statistics toolkit (statistics.hpp): sample moments, Welford
// accumulation with Chan's pairwise merge, histograms, mid-ranks and rank correlation.
#include "graintrace/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "graintrace/core/error.hpp"

namespace graintrace::analysis {
namespace {
constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double mean(std::span<const double> values) {
  if (values.empty()) return k_nan;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double median(std::span<const double> values) {
  if (values.empty()) return k_nan;
  std::vector<double> copy(values.begin(), values.end());
  const std::size_t mid = copy.size() / 2;
  std::nth_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(mid), copy.end());
  const double upper = copy[mid];
  if (copy.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(copy.begin(), copy.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

double standard_deviation(std::span<const double> values, int ddof) {
  const auto n = static_cast<double>(values.size());
  if (values.empty() || n - ddof <= 0.0) return k_nan;
  const double m = mean(values);
  double ss = 0.0;
  for (double v : values) ss += (v - m) * (v - m);
  return std::sqrt(ss / (n - ddof));
}

void RunningStats::add(double value) {
  if (count_ == 0) {
    min_ = max_ = value;
  } else {
    min_ = std::min(min_, value);
    max_ = std::max(max_, value);
  }
  ++count_;
  const double delta = value - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_ += delta * (value - mean_);
}

void RunningStats::merge(const RunningStats& other) {
  if (other.count_ == 0) return;
  if (count_ == 0) {
    *this = other;
    return;
  }
  const auto na = static_cast<double>(count_);
  const auto nb = static_cast<double>(other.count_);
  const double n = na + nb;
  const double delta = other.mean_ - mean_;
  mean_ += delta * nb / n;
  m2_ += other.m2_ + delta * delta * na * nb / n;
  count_ += other.count_;
  min_ = std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
}

double RunningStats::mean() const { return count_ == 0 ? k_nan : mean_; }
double RunningStats::variance() const {
  return count_ == 0 ? k_nan : std::max(0.0, m2_ / static_cast<double>(count_));
}
double RunningStats::standard_deviation() const { return std::sqrt(variance()); }
double RunningStats::min() const { return count_ == 0 ? k_nan : min_; }
double RunningStats::max() const { return count_ == 0 ? k_nan : max_; }

Histogram::Histogram(std::vector<double> edges) : edges_(std::move(edges)) {
  if (edges_.size() < 2) throw bad_input("histogram: need at least two bin edges");
  for (std::size_t k = 1; k < edges_.size(); ++k) {
    if (!(edges_[k] > edges_[k - 1])) {
      throw bad_input("histogram: bin edges must be strictly increasing (edge " +
                      std::to_string(k) + ")");
    }
  }
  counts_.assign(edges_.size() - 1, 0.0);
}

Histogram Histogram::linear(double lo, double hi, std::size_t bins) {
  if (bins == 0 || !(hi > lo)) throw bad_input("histogram: linear bins need bins > 0 and hi > lo");
  std::vector<double> edges(bins + 1);
  for (std::size_t k = 0; k <= bins; ++k) {
    edges[k] = lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(bins);
  }
  edges.back() = hi;
  return Histogram(std::move(edges));
}

Histogram Histogram::logarithmic(double lo, double hi, std::size_t bins_per_decade) {
  if (!(lo > 0.0) || !(hi > lo) || bins_per_decade == 0) {
    throw bad_input("histogram: logarithmic bins need 0 < lo < hi and bins_per_decade > 0");
  }
  const double decades = std::log10(hi / lo);
  const auto bins = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(decades * static_cast<double>(bins_per_decade) - 1e-9)));
  std::vector<double> edges(bins + 1);
  for (std::size_t k = 0; k <= bins; ++k) {
    edges[k] = lo * std::pow(10.0, static_cast<double>(k) / static_cast<double>(bins_per_decade));
  }
  edges.back() = hi;
  if (bins >= 1 && !(edges[bins] > edges[bins - 1])) edges.erase(edges.end() - 2);
  return Histogram(std::move(edges));
}

void Histogram::add(double value, double weight) {
  if (std::isnan(value)) {
    invalid_ += weight;
  } else if (value < edges_.front()) {
    underflow_ += weight;
  } else if (value > edges_.back()) {
    overflow_ += weight;
  } else {
    auto it = std::upper_bound(edges_.begin(), edges_.end(), value);
    auto bin = static_cast<std::size_t>(it - edges_.begin());
    bin = bin == 0 ? 0 : bin - 1;
    if (bin >= counts_.size()) bin = counts_.size() - 1;
    counts_[bin] += weight;
  }
}

void Histogram::merge(const Histogram& other) {
  if (other.edges_ != edges_) throw bad_input("histogram: merge needs identical bin edges");
  for (std::size_t k = 0; k < counts_.size(); ++k) counts_[k] += other.counts_[k];
  underflow_ += other.underflow_;
  overflow_ += other.overflow_;
  invalid_ += other.invalid_;
}

double Histogram::total() const {
  return std::accumulate(counts_.begin(), counts_.end(), 0.0) + underflow_ + overflow_ + invalid_;
}

std::vector<double> Histogram::density() const {
  std::vector<double> out(counts_.size(), 0.0);
  const double t = total();
  if (t <= 0.0) return out;
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    out[k] = counts_[k] / (t * (edges_[k + 1] - edges_[k]));
  }
  return out;
}

std::vector<double> mid_ranks(std::span<const double> values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(n, 0.0);
  std::size_t k = 0;
  while (k < n) {
    std::size_t end = k + 1;
    while (end < n && values[order[end]] == values[order[k]]) ++end;
    // Positions k..end-1 hold ranks k+1..end; their mean is (k + 1 + end) / 2.
    const double rank = 0.5 * static_cast<double>(k + 1 + end);
    for (std::size_t m = k; m < end; ++m) ranks[order[m]] = rank;
    k = end;
  }
  return ranks;
}

double pearson(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) {
    throw bad_input("correlation: samples differ in size (" + std::to_string(x.size()) +
                    " vs " + std::to_string(y.size()) + ")");
  }
  if (x.size() < 2) return k_nan;
  const double mx = mean(x);
  const double my = mean(y);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
  }
  if (sxx <= 0.0 || syy <= 0.0) return k_nan;
  return sxy / std::sqrt(sxx * syy);
}

double spearman(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) {
    throw bad_input("spearman: samples differ in size (" + std::to_string(x.size()) + " vs " +
                    std::to_string(y.size()) + ")");
  }
  const std::vector<double> rx = mid_ranks(x);
  const std::vector<double> ry = mid_ranks(y);
  return pearson(rx, ry);
}

}  // namespace graintrace::analysis
