// Random loose packings: random sequential addition of non-overlapping spheres in a cubic
// periodic cell, largest first (which lets the packing reach a higher fraction than random
// order), at a chosen solid fraction. Deterministic for a seed.
#pragma once
#include <cstdint>

#include "graintrace/io/particles.hpp"
#include "graintrace/packing/size_distribution.hpp"

namespace graintrace::packing {

/// What to generate.
struct RandomPackingSpec {
  std::int64_t count = 6400;             ///< number of spheres
  double solid_fraction = 0.3;           ///< solids volume / cell volume
  SizeDistribution sizes{0.075e-3, 0.165e-3, 0.28e-3};  ///< diameters
  std::uint64_t seed = 1;                ///< RNG seed
  double density = 2650;                 ///< kg/m^3
  std::int64_t max_attempts = 1000000;   ///< placement tries per sphere before giving up
};

/// Highest solid fraction we let random placement attempt; random sequential addition of
/// equal spheres saturates at 0.382 (Torquato, Uche & Stillinger 2006), a size spread a bit higher.
inline constexpr double max_random_solid_fraction = 0.5;

/// Generates the packing; throws bad_input (naming the key) for impossible requests.
[[nodiscard]] io::ParticleData make_random_packing(const RandomPackingSpec& spec);

/// Solid fraction of spheres in their cell (overlaps not subtracted).
[[nodiscard]] double sphere_solid_fraction(const io::ParticleData& particles);
/// Largest overlap between any two spheres divided by the smaller radius (0 when none), with
/// the pair's row indices; O(N) with a bin grid.
struct OverlapReport {
  double max_relative_overlap = 0;
  std::size_t first = 0, second = 0;
  std::size_t overlapping_pairs = 0;
};
[[nodiscard]] OverlapReport find_overlaps(const io::ParticleData& particles);

}  // namespace graintrace::packing
