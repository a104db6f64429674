// Particle shapes and their mass properties. A shape is data: a list of member spheres
// (offset, radius) in a body frame of unit size; a particle is an instance of a shape scaled by
// its own size, the nominal radius r (for a sphere, its radius). The paper's second assembly is
// the 7-sphere octahedral cluster (a central sphere and six equal satellites on +-x, +-y, +-z);
// any other rigid cluster is just another table.
//
// Mass properties are those of the UNION of the (overlapping) members, not of the separate
// members: union_mass_properties integrates volume, first and second moments over the union's
// boundary (divergence theorem) with the exposed arcs of each member's latitude circles found in
// closed form and Gauss-Legendre quadrature between the latitudes where the arcs change their
// structure, so the result converges spectrally (tests/geom/test_shape.cpp shows it against the
// closed-form lens and cluster volumes). They are computed once per shape, at unit size and unit
// density, and scale per particle as mass = rho V r^3, moments = rho J r^5.
#pragma once
#include <graintrace/geom/vector.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace graintrace::geom {

/// Density of quartz, the paper's grains, kg/m^3.
inline constexpr double k_quartz_density = 2650.0;

/// One member sphere of a shape, in the body frame of a unit-size particle.
struct SubSphere {
  Vec3 centre;    ///< centre in the body frame, units of the nominal radius
  double radius;  ///< radius, units of the nominal radius
};

/// Volume, centre and inertia of a union of spheres at unit size and unit density.
struct UnionMassProperties {
  double volume = 0.0;                    ///< V, units of r^3
  Vec3 centre = Vec3::Zero();             ///< centre of mass in the shape's input frame, units of r
  Mat3 inertia = Mat3::Zero();            ///< inertia tensor about the centre (input axes), rho = 1, units of r^5
  Vec3 principal_moments = Vec3::Zero();  ///< eigenvalues of `inertia`, ascending, units of r^5
  Mat3 principal_axes = Mat3::Identity(); ///< columns: principal axes in the input frame (right-handed)
  [[nodiscard]] bool isotropic() const { return principal_moments[0] == principal_moments[2]; }
};

/// Mass properties of the union of `spheres` (overlaps counted once). `order`: Gauss-Legendre
/// points per latitude interval (16 reaches rounding for the shapes tested; 4.. 64 accepted).
/// A centre within 1e-13 of the origin is set to zero and moments equal to within 1e-12
/// (relative) are made equal, with the input axes kept (for an isotropic shape in their
/// input order too, so its body frame is its input frame), so symmetric shapes stay exact.
/// Throws bad_input for an empty list, non-finite centres or non-positive radii.
[[nodiscard]] UnionMassProperties union_mass_properties(std::span<const SubSphere> spheres, int order = 16);

/// A named rigid arrangement of member spheres.
struct Shape {
  std::string name;                ///< "sphere", "cluster7", ...
  std::vector<SubSphere> spheres;  ///< member spheres, body frame, unit size
  /// True for the plain sphere (one member of unit radius at the origin).
  [[nodiscard]] bool is_sphere() const;
};

/// Parameters of the octahedral 7-sphere cluster, in units of the nominal radius r.
struct OctahedralCluster {
  double central_radius = 0.8;     ///< Kuhn's DEMPLA inputs
  double satellite_radius = 0.6;   ///< Kuhn's DEMPLA inputs
  double satellite_distance = 0.64;///< centre of the central sphere to a satellite's centre (Kuhn's inputs)
};

/// The shape: member 0 the central sphere, members 1..6 on +x, -x, +y, -y, +z, -z. Throws
/// bad_input (naming the key) for non-positive or non-finite parameters.
[[nodiscard]] Shape octahedral_cluster(const OctahedralCluster& parameters = {}, std::string name = "cluster7");

/// A shape ready for the kernel: members in its principal frame about its centre of mass, and
/// the union's mass properties at unit size and unit density.
struct BodyShape {
  std::vector<SubSphere> members;   ///< centres relative to the centre of mass, principal axes
  double volume = 4.0 / 3.0 * 3.14159265358979323846;  ///< union volume, r^3 (default: the unit sphere)
  Vec3 principal_moments = Vec3::Constant(0.4 * volume);  ///< about the centre, rho = 1, r^5
  double outer_radius = 1.0;        ///< max |centre| + radius over members (from the centre of mass), r
  bool sphere = true;               ///< the plain sphere
};

/// The shapes of a scene; particles refer to them by index (their species).
class ShapeTable {
 public:
  /// A table holding the unit sphere as shape 0.
  ShapeTable();
  /// Append a shape (its mass properties computed now), returning its index.
  std::int32_t add(Shape shape);
  [[nodiscard]] const Shape& operator[](std::int32_t index) const { return shapes_.at(static_cast<std::size_t>(index)); }
  /// The kernel's form of shape `index`.
  [[nodiscard]] const BodyShape& body(std::int32_t index) const { return bodies_.at(static_cast<std::size_t>(index)); }
  [[nodiscard]] std::int32_t size() const { return static_cast<std::int32_t>(shapes_.size()); }
  /// True when every shape is the plain sphere (the fast sphere-only kernel applies).
  [[nodiscard]] bool spheres_only() const;
  /// Index of the shape named `name`, or -1.
  [[nodiscard]] std::int32_t find(const std::string& name) const;

 private:
  std::vector<Shape> shapes_;
  std::vector<BodyShape> bodies_;
};

/// The unit sphere.
[[nodiscard]] Shape sphere_shape();
/// The kernel's form of `shape` (union mass properties, principal frame).
[[nodiscard]] BodyShape body_shape(const Shape& shape);
/// Mass of a solid sphere of radius r (m) and density rho (kg/m^3): (4/3) pi r^3 rho, kg.
[[nodiscard]] double sphere_mass(double radius, double density = k_quartz_density);
/// Moment of inertia of a solid sphere about a diameter: (2/5) m r^2, kg m^2.
[[nodiscard]] double sphere_inertia(double radius, double density = k_quartz_density);

/// Mass, centre and principal moments of a scaled shape.
struct MassProperties {
  double mass;      ///< kg
  Vec3 inertia;     ///< principal moments of inertia about the centre of mass, kg m^2
};
/// Mass properties of `shape` scaled by `size` (its nominal radius, m) at `density`:
/// mass rho V size^3, moments rho J size^5 (spheres in closed form).
[[nodiscard]] MassProperties mass_properties(const Shape& shape, double size, double density = k_quartz_density);
/// The same from a BodyShape.
[[nodiscard]] MassProperties mass_properties(const BodyShape& shape, double size, double density = k_quartz_density);

}  // namespace graintrace::geom
