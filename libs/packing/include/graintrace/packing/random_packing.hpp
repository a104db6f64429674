// Random loose packings: random sequential addition of non-overlapping particles in a cubic
// periodic cell, largest first (which lets the packing reach a higher fraction than random
// order), at a chosen solid fraction. Deterministic for a seed. Particles are spheres or the
// octahedral 7-sphere cluster (geom/shape.hpp): a cluster's size is its nominal radius r = D/2
// with D drawn from the size distribution (so its outer diameter is 1.24 D and its
// volume-equivalent diameter 1.033 D for Kuhn's 0.8 / 0.6 / 0.64), it gets a uniformly random
// orientation, and it is accepted when none of its member spheres overlaps a member of another
// particle; the solid fraction counts the union's volume.
#pragma once
#include <cstdint>
#include <string>

#include <graintrace/geom/shape.hpp>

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
  std::string shape = "sphere";          ///< "sphere" or "cluster7" (octahedral 7-sphere cluster)
  geom::OctahedralCluster cluster;       ///< the cluster's member sizes, units of the nominal radius
};

/// The geom form of a file's shape table (shape s: its sub-spheres in CSR order).
[[nodiscard]] std::vector<geom::Shape> shapes_of(const io::ShapeTable& table);

/// Highest solid fraction we let random placement attempt; random sequential addition of
/// equal spheres saturates at 0.382 (Torquato, Uche & Stillinger 2006), a size spread a bit higher.
inline constexpr double max_random_solid_fraction = 0.5;

/// Generates the packing; throws bad_input (naming the key) for impossible requests.
[[nodiscard]] io::ParticleData make_random_packing(const RandomPackingSpec& spec);

/// Solid fraction of spheres in their cell (overlaps not subtracted).
[[nodiscard]] double sphere_solid_fraction(const io::ParticleData& particles);
/// Solid fraction of the particles in their cell: each particle the union of its shape's
/// member spheres (sphere-only packings: sphere_solid_fraction).
[[nodiscard]] double solid_fraction(const io::ParticleData& particles);
/// Largest overlap between any two particles' member spheres (spheres: the particles)
/// divided by the smaller member radius (0 when none), with the particles' row indices; never
/// between two members of one particle; O(N) with a bin grid.
struct OverlapReport {
  double max_relative_overlap = 0;
  std::size_t first = 0, second = 0;
  std::size_t overlapping_pairs = 0;
};
[[nodiscard]] OverlapReport find_overlaps(const io::ParticleData& particles);

}  // namespace graintrace::packing
