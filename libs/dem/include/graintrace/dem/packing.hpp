// Random initial scenes for tests, benchmarks and quick runs: non-overlapping spheres placed by
// random sequential insertion in a cubic periodic cell (a "gas" to be compacted by a servo).
#pragma once
#include <graintrace/dem/system.hpp>

#include <cstdint>

namespace graintrace::dem {

struct RandomGasOptions {
  std::int64_t count = 1000;         ///< number of spheres
  double min_radius = 0.075e-3;      ///< m
  double max_radius = 0.105e-3;      ///< m (radii uniform in [min, max])
  double solid_fraction = 0.35;      ///< solid volume / cell volume of the cube, 1 (RSA jams near 0.38)
  std::uint64_t seed = 1;            ///< random seed
  std::string model = "hertz_mindlin";///< contact model (registry name)
  geom::Shape shape = geom::sphere_shape();  ///< particle shape; radii are its nominal radius r
};

/// A System of `count` non-overlapping particles at rest in a cube (non-sphere shapes: random
/// orientations, kept apart by their outer radius, solid fraction from the union volume);
/// throws bad_input when insertion fails (solid fraction too high).
[[nodiscard]] System random_gas(const RandomGasOptions& options);

}  // namespace graintrace::dem
