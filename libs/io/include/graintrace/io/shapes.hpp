// The shape table of a file (/shapes, data_schema/particles.yaml) as the engine and the
// analyses use it: each shape's members with its union mass properties and principal frame
// (geom::ShapeTable), so member positions follow from a particle's centre and orientation as
// x + R(q) (r s_k) whatever the shape.
#pragma once
#include <string>

#include "graintrace/geom/shape.hpp"
#include "graintrace/io/particles.hpp"

namespace graintrace::io {

/// geom::ShapeTable of `shapes` read from `file` (named in errors): shape 0 must be the unit
/// sphere; a shape whose mass properties cannot be computed is bad_input naming /shapes.
[[nodiscard]] geom::ShapeTable shape_table(const ShapeTable& shapes, const std::string& file);

}  // namespace graintrace::io
