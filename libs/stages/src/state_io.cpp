#include "graintrace/stages/state_io.hpp"

#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/io/particles.hpp>
#include <graintrace/io/schema.hpp>
#include <graintrace/io/shapes.hpp>

#include <algorithm>
#include <numeric>
#include <unordered_map>

namespace graintrace::stages {

namespace {

geom::Mat3 from_row_major(const std::vector<double>& v) {
  geom::Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[3 * r + c];
  return m;
}


}  // namespace

std::vector<double> row_major(const geom::Mat3& m) {
  std::vector<double> v(9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v[3 * r + c] = m(r, c);
  return v;
}

Scene read_scene(const std::string& path) {
  const io::File file = io::open_checked(path, {"graintrace.packing", "graintrace.state", "graintrace.triax"});
  const io::Group root = file.root();
  const io::ParticleData data = io::read_particles(root);
  Scene scene;
  scene.kind = io::read_stamp(file).name;
  dem::System& system = scene.system;
  system.shapes = io::shape_table(data.shapes, path);
  system.density = data.density;
  const geom::Mat3 lattice = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data.cell.data());
  if (!(lattice.determinant() > 0)) throw bad_input(path + ": dataset /particles/all/box/edges: cell has no positive volume");
  system.cell = geom::PeriodicCell(lattice);
  scene.reference_lattice = lattice;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const double r = data.radius[k];
    const geom::Vec3 x(data.position[3 * k], data.position[3 * k + 1], data.position[3 * k + 2]);
    // Spheres: (2/5) m r^2; other shapes: the union's mean principal moment for this mass (the
    // kernel takes the principal moments from the shape table).
    const geom::BodyShape& body = system.shapes.body(data.species[k]);
    const double inertia =
        body.sphere ? 0.4 * data.mass[k] * r * r : data.mass[k] / body.volume * r * r * body.principal_moments.sum() / 3.0;
    const std::size_t row = system.particles.add(data.id[k], r, data.mass[k], inertia, x, data.species[k]);
    system.particles.velocity[row] = geom::Vec3(data.velocity[3 * k], data.velocity[3 * k + 1], data.velocity[3 * k + 2]);
    system.particles.angular_velocity[row] =
        geom::Vec3(data.angular_velocity[3 * k], data.angular_velocity[3 * k + 1], data.angular_velocity[3 * k + 2]);
    system.particles.orientation[row] = geom::Quat(data.orientation[4 * k], data.orientation[4 * k + 1],
                                                   data.orientation[4 * k + 2], data.orientation[4 * k + 3]);
  }
  {
    std::vector<std::int64_t> ids = data.id;
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
      throw bad_input(path + ": dataset /particles/all/id holds a repeated id");
  }
  if (scene.kind == "graintrace.packing") return scene;

  system.cell.set_velocity_gradient(from_row_major(root.read<double>("cell/velocity_gradient")));
  scene.reference_lattice = from_row_major(root.read<double>("cell/reference_edges")).transpose();
  const io::Group simulation = root.open_group("simulation");
  system.step = simulation.integer_attribute("step");
  system.time = simulation.real_attribute("time");
  // The contact law and the model's history layout as the file declares them.
  const io::Group law_group = root.open_group("contact_law");
  contact::ContactLaw law;
  law.model = law_group.string_attribute("model");
  const std::size_t model_index = contact::find_model(law.model);
  const auto names = root.read_strings("contact_law/parameter");
  const auto values = root.read<double>("contact_law/value");
  if (names.size() != values.size())
    throw bad_input(path + ": datasets /contact_law/parameter and /contact_law/value differ in length");
  std::map<std::string, double, std::less<>> given;
  for (std::size_t k = 0; k < names.size(); ++k) given[names[k]] = values[k];
  scene.law = contact::make_law(law.model, given, path + ": /contact_law");
  const contact::ModelInfo& model = contact::k_models[model_index];
  const auto fields = root.read_strings("contact_law/history_field");
  bool same_layout = fields.size() == model.history.size();
  for (std::size_t f = 0; same_layout && f < fields.size(); ++f) same_layout = fields[f] == model.history[f].name;
  if (!same_layout)
    throw bad_input(path + ": dataset /contact_law/history_field does not list the history fields of model '" +
                    law.model + "' as this program defines them");
  const auto ids = root.read<std::int64_t>("contacts/particle_id");
  const auto subs = root.read<std::int32_t>("contacts/sub_sphere");
  const auto images = root.read<std::int32_t>("contacts/image");
  const auto normal = root.read<double>("contacts/normal");
  const auto overlap = root.read<double>("contacts/overlap");
  const auto normal_force = root.read<double>("contacts/normal_force");
  const auto tangential = root.read<double>("contacts/tangential_force");
  const auto sliding = root.read<std::uint8_t>("contacts/sliding");
  io::Shape history_shape;
  const auto history = root.read<double>("contacts/history", &history_shape);
  const std::size_t width = model.history_width;
  if (history_shape.size() != 2 || history_shape[0] != sliding.size() || history_shape[1] != width)
    throw bad_input(path + ": dataset /contacts/history: expected shape [" + std::to_string(sliding.size()) + ", " +
                    std::to_string(width) + "] for model '" + law.model + "'");
  for (std::size_t c = 0; c < sliding.size(); ++c) {
    dem::ContactRecord record{};
    record.branch = record.force = record.tangential_displacement = geom::Vec3::Zero();
    record.first_id = ids[2 * c];
    record.second_id = ids[2 * c + 1];
    if (subs.size() != ids.size())
      throw bad_input(path + ": dataset /contacts/sub_sphere: expected " + std::to_string(ids.size() / 2) + " rows");
    record.first_sub = subs[2 * c];
    record.second_sub = subs[2 * c + 1];
    record.image = geom::Vec3i(images[3 * c], images[3 * c + 1], images[3 * c + 2]);
    record.normal = geom::Vec3(normal[3 * c], normal[3 * c + 1], normal[3 * c + 2]);
    record.overlap = overlap[c];
    record.normal_force = normal_force[c];
    record.tangential_force = geom::Vec3(tangential[3 * c], tangential[3 * c + 1], tangential[3 * c + 2]);
    record.sliding = sliding[c] != 0;
    record.history.assign(history.begin() + static_cast<std::ptrdiff_t>(c * width),
                          history.begin() + static_cast<std::ptrdiff_t>((c + 1) * width));
    scene.contacts.push_back(std::move(record));
  }
  return scene;
}

void write_contact_law(const io::Group& root, const dem::System& system) {
  const io::Group law = root.create_group("contact_law");
  law.set_attribute("model", system.law.model);
  std::vector<std::string> names;
  std::vector<double> values;
  for (const auto& [name, value] : system.law.values) {
    names.push_back(name);
    values.push_back(value);
  }
  law.write_strings("parameter", names, "");
  law.write("value", values, {values.size()}, "");
  std::vector<std::string> fields, units;
  std::vector<std::int32_t> widths, odd;
  for (const contact::HistoryField& f : system.contacts.history_fields()) {
    fields.emplace_back(f.name);
    units.emplace_back(f.unit);
    widths.push_back(f.width);
    odd.push_back(f.odd ? 1 : 0);
  }
  law.write_strings("history_field", fields, "");
  law.write_strings("history_unit", units, "");
  law.write("history_width", widths, {widths.size()}, "");
  law.write("history_odd", odd, {odd.size()}, "");
}

FileView file_view(const dem::System& system) {
  FileView view;
  const dem::Particles& p = system.particles;
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  io::ParticleData& data = view.particles;
  data.resize(p.size());
  std::unordered_map<std::int64_t, geom::Vec3i> shift_of;  // id -> lattice shift removed by wrapping
  const geom::Mat3& h = system.cell.lattice();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) data.cell[3 * r + c] = h(r, c);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t row = order[k];
    data.id[k] = p.id[row];
    data.species[k] = p.species[row];
    data.radius[k] = p.radius[row];
    data.mass[k] = p.mass[row];
    const geom::Wrapped wrapped = system.cell.wrap(p.position[row]);
    const geom::Vec3& x = wrapped.position;
    shift_of[p.id[row]] = wrapped.shift;
    for (int a = 0; a < 3; ++a) {
      data.position[3 * k + a] = x[a];
      data.velocity[3 * k + a] = p.velocity[row][a];
      data.angular_velocity[3 * k + a] = p.angular_velocity[row][a];
    }
    const geom::Quat& q = p.orientation[row];
    data.orientation[4 * k] = q.w();
    data.orientation[4 * k + 1] = q.x();
    data.orientation[4 * k + 2] = q.y();
    data.orientation[4 * k + 3] = q.z();
  }
  for (std::int32_t s = 0; s < system.shapes.size(); ++s) {
    const geom::Shape& shape = system.shapes[s];
    data.shapes.name.push_back(shape.name);
    data.shapes.sphere_offset.push_back(static_cast<std::int64_t>(data.shapes.sphere_radius.size()));
    for (const auto& sphere : shape.spheres) {
      for (int a = 0; a < 3; ++a) data.shapes.sphere_center.push_back(sphere.centre[a]);
      data.shapes.sphere_radius.push_back(sphere.radius);
    }
  }
  data.shapes.sphere_offset.push_back(static_cast<std::int64_t>(data.shapes.sphere_radius.size()));
  data.density = system.density;
  view.contacts = dem::contact_records(system);
  for (auto& r : view.contacts) {
    // l = x_b + H m - x_a with x = wrapped + H n  =>  m' = m + n_b - n_a between wrapped positions.
    r.image += shift_of.at(r.second_id) - shift_of.at(r.first_id);
  }
  return view;
}

void write_state(const io::Group& root, const dem::System& system, const geom::Mat3& reference_lattice,
                 const std::string& stage) {
  const FileView view = file_view(system);
  io::write_particles(root, view.particles);
  const io::Group cell = root.create_group("cell");
  cell.write("velocity_gradient", row_major(system.cell.velocity_gradient()), {3, 3}, "s-1");
  cell.write("reference_edges", row_major(reference_lattice.transpose()), {3, 3}, "m");
  const auto& records = view.contacts;
  const hsize_t c = records.size();
  std::vector<std::int64_t> ids;
  std::vector<std::int32_t> sub, images;
  std::vector<double> normal, overlap, normal_force, tangential, history;
  std::vector<std::uint8_t> sliding;
  for (const auto& r : records) {
    history.insert(history.end(), r.history.begin(), r.history.end());
    ids.insert(ids.end(), {r.first_id, r.second_id});
    sub.insert(sub.end(), {r.first_sub, r.second_sub});
    images.insert(images.end(), {r.image[0], r.image[1], r.image[2]});
    normal.insert(normal.end(), {r.normal[0], r.normal[1], r.normal[2]});
    overlap.push_back(r.overlap);
    normal_force.push_back(r.normal_force);
    tangential.insert(tangential.end(), {r.tangential_force[0], r.tangential_force[1], r.tangential_force[2]});
    sliding.push_back(r.sliding ? 1 : 0);
  }
  const io::Group contacts = root.create_group("contacts");
  contacts.write("particle_id", ids, {c, 2}, "");
  contacts.write("sub_sphere", sub, {c, 2}, "");
  contacts.write("image", images, {c, 3}, "");
  contacts.write("normal", normal, {c, 3}, "1");
  contacts.write("overlap", overlap, {c}, "m");
  contacts.write("normal_force", normal_force, {c}, "N");
  contacts.write("tangential_force", tangential, {c, 3}, "N");
  contacts.write("sliding", sliding, {c}, "");
  contacts.write("history", history, {c, static_cast<hsize_t>(system.contacts.history_width())}, "");
  write_contact_law(root, system);
  const io::Group simulation = root.create_group("simulation");
  simulation.set_attribute("step", system.step);
  simulation.set_attribute("time", system.time);
  simulation.set_attribute("stage", stage);
  simulation.set_attribute("contact_model", system.law.model);
}

}  // namespace graintrace::stages
