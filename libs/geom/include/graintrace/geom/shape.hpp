// Particle shapes and their mass properties. A shape is a list of sub-spheres in a body frame
// of unit size; a particle is an instance of a shape scaled by its own size (for a sphere, its
// radius). Only single spheres are simulated today, but the table is general so that the
// paper's 7-sphere clusters (a central sphere and six octahedral satellites) slot in later.
#pragma once
#include <graintrace/geom/vector.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace graintrace::geom {

/// Density of quartz, the paper's grains, kg/m^3.
inline constexpr double k_quartz_density = 2650.0;

/// One sphere of a shape, in the body frame of a unit-size particle.
struct SubSphere {
  Vec3 centre;    ///< centre in the body frame, units of the particle size
  double radius;  ///< radius, units of the particle size
};

/// A named rigid arrangement of sub-spheres.
struct Shape {
  std::string name;               ///< "sphere", "cluster7", ...
  std::vector<SubSphere> spheres; ///< sub-spheres, body frame, unit size
  /// True for the plain sphere (one sub-sphere of unit radius at the origin).
  [[nodiscard]] bool is_sphere() const;
};

/// Mass, centre and principal moments of a scaled shape.
struct MassProperties {
  double mass;      ///< kg
  Vec3 inertia;     ///< principal moments of inertia about the centre of mass, kg m^2
};

/// The shapes of a scene; particles refer to them by index (their species).
class ShapeTable {
 public:
  /// A table holding the unit sphere as shape 0.
  ShapeTable();
  /// Append a shape, returning its index.
  std::int32_t add(Shape shape);
  [[nodiscard]] const Shape& operator[](std::int32_t index) const { return shapes_.at(static_cast<std::size_t>(index)); }
  [[nodiscard]] std::int32_t size() const { return static_cast<std::int32_t>(shapes_.size()); }
  /// True when every shape is the plain sphere (the fast sphere-only kernel applies).
  [[nodiscard]] bool spheres_only() const;
  /// Index of the shape named `name`, or -1.
  [[nodiscard]] std::int32_t find(const std::string& name) const;

 private:
  std::vector<Shape> shapes_;
};

/// The unit sphere.
[[nodiscard]] Shape sphere_shape();
/// Mass of a solid sphere of radius r (m) and density rho (kg/m^3): (4/3) pi r^3 rho, kg.
[[nodiscard]] double sphere_mass(double radius, double density = k_quartz_density);
/// Moment of inertia of a solid sphere about a diameter: (2/5) m r^2, kg m^2.
[[nodiscard]] double sphere_inertia(double radius, double density = k_quartz_density);
/// Mass properties of `shape` scaled by `size` (m); spheres exactly, overlapping clusters
/// throw bad_input until their union volume integration is written.
[[nodiscard]] MassProperties mass_properties(const Shape& shape, double size, double density = k_quartz_density);

}  // namespace graintrace::geom
