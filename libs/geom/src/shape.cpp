// Shape table and mass properties (see shape.hpp).
#include <graintrace/core/error.hpp>
#include <graintrace/geom/shape.hpp>

#include <numbers>

namespace graintrace::geom {

bool Shape::is_sphere() const {
  return spheres.size() == 1 && spheres[0].radius == 1.0 && spheres[0].centre.isZero(0.0);
}

ShapeTable::ShapeTable() { shapes_.push_back(sphere_shape()); }

std::int32_t ShapeTable::add(Shape shape) {
  if (shape.spheres.empty()) throw bad_input("shape table: shape '" + shape.name + "' has no sub-spheres");
  shapes_.push_back(std::move(shape));
  return static_cast<std::int32_t>(shapes_.size() - 1);
}

bool ShapeTable::spheres_only() const {
  for (const Shape& s : shapes_) {
    if (!s.is_sphere()) return false;
  }
  return true;
}

std::int32_t ShapeTable::find(const std::string& name) const {
  for (std::size_t k = 0; k < shapes_.size(); ++k) {
    if (shapes_[k].name == name) return static_cast<std::int32_t>(k);
  }
  return -1;
}

Shape sphere_shape() { return Shape{"sphere", {SubSphere{Vec3::Zero(), 1.0}}}; }

double sphere_mass(double radius, double density) {
  return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density;
}

double sphere_inertia(double radius, double density) {
  return 0.4 * sphere_mass(radius, density) * radius * radius;
}

MassProperties mass_properties(const Shape& shape, double size, double density) {
  if (shape.is_sphere()) {
    const double i = sphere_inertia(size, density);
    return {sphere_mass(size, density), Vec3::Constant(i)};
  }
  throw bad_input("mass properties of shape '" + shape.name +
                  "': only single spheres are supported so far (cluster union integration is not written)");
}

}  // namespace graintrace::geom
