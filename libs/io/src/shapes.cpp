#include "graintrace/io/shapes.hpp"

#include "graintrace/core/error.hpp"

namespace graintrace::io {

geom::ShapeTable shape_table(const ShapeTable& shapes, const std::string& file) {
  geom::ShapeTable table;  // holds the unit sphere as shape 0
  for (std::size_t s = 0; s < shapes.name.size(); ++s) {
    geom::Shape shape;
    shape.name = shapes.name[s];
    for (auto k = shapes.sphere_offset[s]; k < shapes.sphere_offset[s + 1]; ++k) {
      const auto u = static_cast<std::size_t>(k);
      shape.spheres.push_back({geom::Vec3(shapes.sphere_center[3 * u], shapes.sphere_center[3 * u + 1],
                                          shapes.sphere_center[3 * u + 2]),
                               shapes.sphere_radius[u]});
    }
    if (s == 0) {
      if (!shape.is_sphere())
        throw bad_input(file + ": dataset /shapes: shape 0 is '" + shape.name + "'; shape 0 must be the unit sphere");
      continue;
    }
    try {
      table.add(std::move(shape));
    } catch (const Error& e) {
      throw bad_input(file + ": dataset /shapes: shape " + std::to_string(s) + ": " + e.what());
    }
  }
  return table;
}

}  // namespace graintrace::io
