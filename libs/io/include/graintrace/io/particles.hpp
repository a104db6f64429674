// Particles in a periodic cell as stored in packing and state files (data_schema/particles.yaml):
// plain row-major arrays, independent of the engine's in-memory layout.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "graintrace/io/h5.hpp"

namespace graintrace::io {

/// Shape table: each shape is a list of sub-spheres in a unit-size body frame (CSR).
struct ShapeTable {
  std::vector<std::string> name;           ///< one per shape
  std::vector<std::int64_t> sphere_offset; ///< S + 1 offsets into the lists below
  std::vector<double> sphere_center;       ///< K x 3, body frame, unit size
  std::vector<double> sphere_radius;       ///< K, unit size
  /// The table with a single shape: a unit sphere.
  [[nodiscard]] static ShapeTable single_sphere();
};

/// Particles and their cell, as in a file.
struct ParticleData {
  std::array<double, 9> cell{};            ///< H row-major: column j is lattice vector j, m
  std::vector<std::int64_t> id;            ///< stable ids
  std::vector<std::int32_t> species;       ///< shape index
  std::vector<double> radius;              ///< scale of the unit shape, m
  std::vector<double> mass;                ///< kg
  std::vector<double> position;            ///< N x 3, m
  std::vector<double> orientation;         ///< N x 4 quaternion (w, x, y, z)
  std::vector<double> velocity;            ///< N x 3 fluctuation about L x, m/s
  std::vector<double> angular_velocity;    ///< N x 3, rad/s
  ShapeTable shapes;                       ///< shapes referred to by `species`
  double density = 0;                      ///< kg/m^3

  [[nodiscard]] std::size_t size() const { return id.size(); }
  /// Resizes every per-particle array to n (identity orientation, zero velocities).
  void resize(std::size_t n);
};

/// Writes /particles/all (with box), /shapes and /material under `root`.
void write_particles(const Group& root, const ParticleData& particles);
/// Reads them; the file must already have been validated against its schema.
[[nodiscard]] ParticleData read_particles(const Group& root);

}  // namespace graintrace::io
