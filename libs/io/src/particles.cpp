#include "graintrace/io/particles.hpp"

#include <cmath>

#include "graintrace/core/error.hpp"

namespace graintrace::io {

ShapeTable ShapeTable::single_sphere() {
  return {{"sphere"}, {0, 1}, {0.0, 0.0, 0.0}, {1.0}};
}

void ParticleData::resize(std::size_t n) {
  id.resize(n);
  species.resize(n, 0);
  radius.resize(n);
  mass.resize(n);
  position.resize(3 * n);
  orientation.resize(4 * n);
  for (std::size_t k = 0; k < n; ++k) orientation[4 * k] = 1.0;
  velocity.resize(3 * n);
  angular_velocity.resize(3 * n);
}

namespace {
std::vector<double> transpose(const std::array<double, 9>& m) {
  return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]};
}
}  // namespace

void write_particles(const Group& root, const ParticleData& p) {
  const hsize_t n = p.size();
  const Group particles = root.create_group("particles");
  const Group all = particles.create_group("all");
  const Group box = all.create_group("box");
  box.set_attribute("dimension", std::int64_t{3});
  box.set_attribute("boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
  box.write("edges", transpose(p.cell), {3, 3}, "m");
  all.write("id", p.id, {n}, "");
  all.write("species", p.species, {n}, "");
  all.write("radius", p.radius, {n}, "m");
  all.write("mass", p.mass, {n}, "kg");
  all.write("position", p.position, {n, 3}, "m");
  all.write("orientation", p.orientation, {n, 4}, "1");
  all.write("velocity", p.velocity, {n, 3}, "m s-1");
  all.write("angular_velocity", p.angular_velocity, {n, 3}, "rad s-1");
  const Group shapes = root.create_group("shapes");
  const hsize_t s = p.shapes.name.size();
  const hsize_t k = p.shapes.sphere_radius.size();
  shapes.write_strings("name", p.shapes.name, "");
  shapes.write("sphere_offset", p.shapes.sphere_offset, {s + 1}, "");
  shapes.write("sphere_center", p.shapes.sphere_center, {k, 3}, "1");
  shapes.write("sphere_radius", p.shapes.sphere_radius, {k}, "1");
  const Group material = root.create_group("material");
  material.write("density", std::vector<double>{p.density}, {1}, "kg m-3");
}

ParticleData read_particles(const Group& root) {
  ParticleData p;
  const auto edges = root.read<double>("particles/all/box/edges");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.cell[3 * c + r] = edges[3 * r + c];
  p.id = root.read<std::int64_t>("particles/all/id");
  p.species = root.read<std::int32_t>("particles/all/species");
  p.radius = root.read<double>("particles/all/radius");
  p.mass = root.read<double>("particles/all/mass");
  p.position = root.read<double>("particles/all/position");
  p.orientation = root.read<double>("particles/all/orientation");
  p.velocity = root.read<double>("particles/all/velocity");
  p.angular_velocity = root.read<double>("particles/all/angular_velocity");
  p.shapes.name = root.read_strings("shapes/name");
  p.shapes.sphere_offset = root.read<std::int64_t>("shapes/sphere_offset");
  p.shapes.sphere_center = root.read<double>("shapes/sphere_center");
  p.shapes.sphere_radius = root.read<double>("shapes/sphere_radius");
  p.density = root.read<double>("material/density").at(0);
  // Semantic checks the schema's shapes cannot express.
  const std::string where = root.file() + ": ";
  const auto shape_count = static_cast<std::int32_t>(p.shapes.name.size());
  {
    const double* h = p.cell.data();  // row-major H
    const double volume = h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) +
                          h[2] * (h[3] * h[7] - h[4] * h[6]);
    if (!std::isfinite(volume) || !(volume > 0))
      throw bad_input(where + "dataset /particles/all/box/edges: the cell has no positive finite volume (found " +
                      std::to_string(volume) + " m3)");
  }
  {
    // Each shape a non-empty, in-range CSR slice of finite centres and positive radii.
    const auto& offset = p.shapes.sphere_offset;
    const auto members = static_cast<std::int64_t>(p.shapes.sphere_radius.size());
    if (offset.size() != p.shapes.name.size() + 1 || offset.empty() || offset.front() != 0 || offset.back() != members ||
        p.shapes.sphere_center.size() != 3 * p.shapes.sphere_radius.size())
      throw bad_input(where + "dataset /shapes/sphere_offset: expected " + std::to_string(p.shapes.name.size() + 1) +
                      " offsets from 0 to " + std::to_string(members) + " matching /shapes/sphere_center");
    for (std::size_t s = 0; s + 1 < offset.size(); ++s)
      if (!(offset[s + 1] > offset[s]))
        throw bad_input(where + "dataset /shapes/sphere_offset: shape " + std::to_string(s) +
                        " has no sub-spheres (offsets must increase)");
    for (std::size_t k = 0; k < p.shapes.sphere_radius.size(); ++k)
      if (!(p.shapes.sphere_radius[k] > 0) || !std::isfinite(p.shapes.sphere_radius[k]) ||
          !std::isfinite(p.shapes.sphere_center[3 * k]) || !std::isfinite(p.shapes.sphere_center[3 * k + 1]) ||
          !std::isfinite(p.shapes.sphere_center[3 * k + 2]))
        throw bad_input(where + "dataset /shapes/sphere_radius or sphere_center: sub-sphere " + std::to_string(k) +
                        " has a non-positive radius or a non-finite centre");
  }
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.species[k] < 0 || p.species[k] >= shape_count)
      throw bad_input(where + "dataset /particles/all/species: row " + std::to_string(k) + " refers to shape " +
                      std::to_string(p.species[k]) + ", expected 0.." + std::to_string(shape_count - 1));
    if (!(p.radius[k] > 0) || !(p.mass[k] > 0))
      throw bad_input(where + "dataset /particles/all/radius or mass: row " + std::to_string(k) +
                      " is not a positive number");
  }
  for (double v : p.position)
    if (!std::isfinite(v)) throw bad_input(where + "dataset /particles/all/position holds NaN or infinity");
  return p;
}

}  // namespace graintrace::io
