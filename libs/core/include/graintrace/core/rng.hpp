// Reproducible random numbers: std::mt19937_64 (fully specified by the C++ standard) with
// our own transforms, because the standard library's distributions differ between
// implementations. Same seed, same bits, on every platform.
#pragma once
#include <cstdint>
#include <random>

namespace graintrace {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1) with 53 random bits.
  [[nodiscard]] double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [low, high).
  [[nodiscard]] double uniform(double low, double high) { return low + (high - low) * uniform(); }
  /// Uniform integer in [0, n), n > 0 (Lemire-free modulo with rejection, unbiased).
  [[nodiscard]] std::uint64_t below(std::uint64_t n);
  /// Standard normal by Box-Muller (no cached second value: the stream stays simple).
  [[nodiscard]] double normal();

 private:
  std::mt19937_64 engine_;
};

}  // namespace graintrace
