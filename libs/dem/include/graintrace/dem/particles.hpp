// Particle state as a structure of arrays: one contiguous std::vector per property, indexed by
// the particle's current row (DESIGN.md §4). Rows are reordered spatially now and then for
// cache locality; `id` is the stable identity that files and journals use.
#pragma once
#include <graintrace/geom/vector.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace graintrace::dem {

using geom::Mat3;
using geom::Quat;
using geom::Vec3;
using geom::Vec3i;

struct Particles {
  std::vector<std::int64_t> id;            ///< stable particle id
  std::vector<std::int32_t> species;       ///< shape index into the System's ShapeTable
  std::vector<double> radius;              ///< size the unit shape is scaled by (sphere radius), m
  std::vector<double> mass;                ///< kg
  std::vector<double> inertia;             ///< moment of inertia (spheres: isotropic), kg m^2
  std::vector<Vec3> position;              ///< centre of mass, world frame, m (wrapped at neighbour rebuilds)
  std::vector<Vec3> velocity;              ///< velocity fluctuation v' about the affine field L x, m/s
  std::vector<Vec3> angular_velocity;      ///< world frame, rad/s
  std::vector<Quat> orientation;           ///< unit quaternion, body to world
  std::vector<Vec3> force;                 ///< net contact force at the last evaluation, N
  std::vector<Vec3> torque;                ///< net contact torque about the centre at the last evaluation, N m

  [[nodiscard]] std::size_t size() const { return id.size(); }
  /// Append one particle at rest; returns its row.
  std::size_t add(std::int64_t particle_id, double particle_radius, double particle_mass, double particle_inertia,
                  const Vec3& particle_position, std::int32_t particle_species = 0);
  /// Reorder rows: row k of the result is row order[k] of the input.
  void permute(const std::vector<std::int32_t>& order);
};

}  // namespace graintrace::dem
