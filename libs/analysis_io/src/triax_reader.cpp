// Triax file reading (triax_reader.hpp): journal streaming, snapshots, pair increments.
#include "graintrace/analysis_io/triax_reader.hpp"

#include <algorithm>
#include <sstream>
#include <cmath>
#include <map>
#include <set>

#include "graintrace/io/particles.hpp"
#include "graintrace/io/row_reader.hpp"
#include "graintrace/core/error.hpp"

namespace graintrace::analysis_io {

namespace {

Mat3 matrix_of(const std::vector<double>& values, bool transpose) {
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) (transpose ? m(c, r) : m(r, c)) = values[static_cast<std::size_t>(3 * r + c)];
  return m;
}

template <typename T>
std::vector<T> read_rows(const io::Group& group, const std::string& name, std::size_t rows, std::size_t columns) {
  io::Shape shape;
  std::vector<T> data = group.read<T>(name, &shape);
  if (data.size() != rows * columns)
    throw bad_input(group.file() + ": dataset " + group.child_path(name) + " has " + std::to_string(data.size()) +
                    " elements, expected " + std::to_string(rows * columns));
  return data;
}

Vec3 nearest_image(const Vec3& point, const Vec3& near, const Mat3& cell, const Mat3& cell_inverse) {
  const Vec3 k = (cell_inverse * (point - near)).array().round().matrix();
  return point - cell * k;
}

struct ContactKey {
  std::int64_t first, second;
  std::int32_t sub_first, sub_second;
  auto operator<=>(const ContactKey&) const = default;
};

ContactKey key_of(const SnapshotContact& c) {
  return {c.particle_id[0], c.particle_id[1], c.sub_sphere[0], c.sub_sphere[1]};
}

}  // namespace

std::uint32_t Snapshot::row(std::int64_t particle_id) const {
  const auto it = row_of_id.find(particle_id);
  if (it == row_of_id.end())
    throw bad_input("snapshot " + info.name + ": particle id " + std::to_string(particle_id) + " is not in /snapshots/" +
                    info.name + "/id");
  return it->second;
}

Vec3 Snapshot::branch(const SnapshotContact& c) const {
  const Vec3 n(c.image[0], c.image[1], c.image[2]);
  return position[row(c.particle_id[1])] + cell * n - position[row(c.particle_id[0])];
}

bool has_record(const io::File& file, std::string_view record) {
  const io::Group root = file.root();
  if (!root.has_attribute("records")) return true;
  std::istringstream names(root.string_attribute("records"));
  for (std::string name; names >> name;)
    if (name == record) return true;
  return false;
}

void require_record(const io::File& file, std::string_view record, std::string_view reader) {
  if (has_record(file, record)) return;
  throw bad_input(file.name() + ": attribute /records = '" + file.root().string_attribute("records") +
                  "': the loading stage recorded no " + std::string(record) + ", which " + std::string(reader) +
                  " reads (rerun it with key 'records' including " + std::string(record) +
                  "; gt-run asks for it when a stage that reads it takes this output)");
}

std::vector<SnapshotInfo> list_snapshots(const io::File& file) {
  const io::Group root = file.root();
  std::vector<SnapshotInfo> list;
  if (!root.has("/snapshots")) return list;
  const io::Group snapshots = root.open_group("/snapshots");
  for (const auto& name : snapshots.children()) {
    if (snapshots.is_dataset(name)) continue;
    const io::Group group = snapshots.open_group(name);
    list.push_back({name, group.real_attribute("strain"), group.integer_attribute("step"), group.real_attribute("time")});
  }
  std::sort(list.begin(), list.end(), [](const SnapshotInfo& x, const SnapshotInfo& y) {
    return x.step != y.step ? x.step < y.step : x.name < y.name;
  });
  return list;
}

std::vector<SnapshotPair> snapshot_pairs(std::span<const SnapshotInfo> snapshots) {
  std::map<std::string, const SnapshotInfo*> by_name;
  for (const auto& s : snapshots) by_name[s.name] = &s;
  std::vector<SnapshotPair> pairs;
  for (const auto& s : snapshots) {
    if (s.name.size() < 2 || s.name.back() != 'a') continue;
    const std::string key = s.name.substr(0, s.name.size() - 1);
    const auto b = by_name.find(key + "b");
    if (b != by_name.end()) pairs.push_back({key, s, *b->second});
  }
  return pairs;
}

Snapshot read_snapshot(const io::File& file, const std::string& name) {
  const io::Group root = file.root();
  const io::Group group = root.open_group("/snapshots/" + name);
  Snapshot s;
  s.info = {name, group.real_attribute("strain"), group.integer_attribute("step"), group.real_attribute("time")};
  s.cell = matrix_of(read_rows<double>(group, "edges", 3, 3), true);
  s.velocity_gradient = matrix_of(read_rows<double>(group, "velocity_gradient", 3, 3), false);
  s.id = group.read<std::int64_t>("id");
  const std::size_t n = s.id.size();
  s.radius = read_rows<double>(group, "radius", n, 1);
  const auto position = read_rows<double>(group, "position", n, 3);
  const auto orientation = read_rows<double>(group, "orientation", n, 4);
  s.position.resize(n);
  s.orientation.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.position[i] = Vec3(position[3 * i], position[3 * i + 1], position[3 * i + 2]);
    s.orientation[i] = Eigen::Quaterniond(orientation[4 * i], orientation[4 * i + 1], orientation[4 * i + 2],
                                          orientation[4 * i + 3]).normalized();
    if (!s.row_of_id.emplace(s.id[i], static_cast<std::uint32_t>(i)).second)
      throw bad_input(file.name() + ": dataset /snapshots/" + name + "/id: particle id " + std::to_string(s.id[i]) +
                      " appears twice");
  }
  const auto pid = group.read<std::int64_t>("contact_particle_id");
  const std::size_t m = pid.size() / 2;
  const auto sub = read_rows<std::int32_t>(group, "contact_sub_sphere", m, 2);
  const auto image = read_rows<std::int32_t>(group, "contact_image", m, 3);
  const auto normal = read_rows<double>(group, "contact_normal", m, 3);
  const auto point = read_rows<double>(group, "contact_point", m, 3);
  const auto force = read_rows<double>(group, "contact_normal_force", m, 1);
  s.contacts.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    SnapshotContact& c = s.contacts[k];
    c.particle_id = {pid[2 * k], pid[2 * k + 1]};
    c.sub_sphere = {sub[2 * k], sub[2 * k + 1]};
    c.image = {image[3 * k], image[3 * k + 1], image[3 * k + 2]};
    c.normal = Vec3(normal[3 * k], normal[3 * k + 1], normal[3 * k + 2]);
    c.point = Vec3(point[3 * k], point[3 * k + 1], point[3 * k + 2]);
    c.normal_force = force[k];
    for (int e = 0; e < 2; ++e)
      if (!s.row_of_id.contains(c.particle_id[static_cast<std::size_t>(e)]))
        throw bad_input(file.name() + ": dataset /snapshots/" + name + "/contact_particle_id: row " + std::to_string(k) +
                        " names particle " + std::to_string(c.particle_id[static_cast<std::size_t>(e)]) +
                        ", which is not in /snapshots/" + name + "/id");
  }
  return s;
}

double final_strain(const io::File& file) {
  const io::Group root = file.root();
  const auto edges = read_rows<double>(root, "/particles/all/box/edges", 3, 3);
  const auto reference = read_rows<double>(root, "/cell/reference_edges", 3, 3);
  if (!(edges[0] > 0) || !(reference[0] > 0))
    throw bad_input(file.name() + ": dataset /cell/reference_edges: H11 must be positive to define the log strain");
  return std::log(edges[0] / reference[0]);
}

MemberRadii MemberRadii::read(const io::File& file) {
  // The final state's particles and shape table, checked as every state reader checks them.
  const io::ParticleData particles = io::read_particles(file.root());
  MemberRadii m;
  m.file_ = file.name();
  m.offset_ = particles.shapes.sphere_offset;
  m.radius_ = particles.shapes.sphere_radius;
  std::vector<std::uint8_t> used(particles.shapes.name.size(), 0);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    used[static_cast<std::size_t>(particles.species[i])] = 1;
    m.species_.emplace(particles.id[i], particles.species[i]);
  }
  const auto& center = particles.shapes.sphere_center;
  for (std::size_t s = 0; s < used.size(); ++s) {
    if (!used[s]) continue;
    const auto k = static_cast<std::size_t>(m.offset_[s]);
    const bool sphere = m.offset_[s + 1] - m.offset_[s] == 1 &&
                        std::abs(center[3 * k]) + std::abs(center[3 * k + 1]) + std::abs(center[3 * k + 2]) < 1e-12 &&
                        std::abs(m.radius_[k] - 1.0) < 1e-12;
    m.spheres_only_ = m.spheres_only_ && sphere;
  }
  return m;
}

double MemberRadii::unit(std::int64_t id, std::int32_t sub) const {
  const auto it = species_.find(id);
  if (it == species_.end())
    throw bad_input(file_ + ": dataset /particles/all/id: a contact names particle " + std::to_string(id) +
                    ", which is not in the file");
  const auto s = static_cast<std::size_t>(it->second);
  const std::int64_t members = offset_[s + 1] - offset_[s];
  if (sub < 0 || sub >= members)
    throw bad_input(file_ + ": dataset /shapes/sphere_offset: a contact names member " + std::to_string(sub) +
                    " of particle " + std::to_string(id) + ", whose shape has " + std::to_string(members));
  return radius_[static_cast<std::size_t>(offset_[s] + sub)];
}

std::vector<analysis::JournalEvent> read_initial_contacts(const io::File& file, double start_strain, bool by_pair) {
  const io::Group root = file.root();
  const io::Group group = root.open_group("/journal/initial");
  const auto pid = group.read<std::int64_t>("particle_id");
  const std::size_t n = pid.size() / 2;
  const auto sub = read_rows<std::int32_t>(group, "sub_sphere", n, 2);
  const auto force = read_rows<double>(group, "normal_force", n, 1);
  const auto strong = read_rows<std::uint8_t>(group, "strong", n, 1);
  std::unordered_map<std::int64_t, std::int32_t> count;
  for (auto id : pid) ++count[id];
  std::vector<analysis::JournalEvent> events;
  events.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    analysis::JournalEvent e;
    e.step = 0;
    e.strain = start_strain;
    e.kind = analysis::JournalEventKind::created;
    e.particle_i = pid[2 * k];
    e.particle_j = pid[2 * k + 1];
    e.subsphere_i = sub[2 * k];
    e.subsphere_j = sub[2 * k + 1];
    e.normal_force = force[k];
    e.contacts_i = count[e.particle_i];
    e.contacts_j = count[e.particle_j];
    events.push_back(e);
  }
  std::set<std::pair<std::int64_t, std::int64_t>> strong_pairs;
  for (std::size_t k = 0; k < n; ++k)
    if (strong[k]) {
      analysis::JournalEvent e = events[k];
      if (by_pair && !strong_pairs.insert(std::minmax(e.particle_i, e.particle_j)).second) continue;
      e.kind = analysis::JournalEventKind::became_strong;
      events.push_back(e);
    }
  return events;
}

std::size_t read_journal(const io::File& file, std::size_t chunk_rows,
                         const std::function<void(std::span<const analysis::JournalEvent>)>& consume) {
  if (chunk_rows == 0) throw std::logic_error("read_journal: chunk_rows must be positive");
  const io::Group journal = file.root().open_group("/journal");
  const io::RowReader step(journal, "step"), strain(journal, "strain"), kind(journal, "kind"),
      particle(journal, "particle_id"), sub(journal, "sub_sphere"), force(journal, "normal_force"),
      count(journal, "contact_count");
  const hsize_t rows = step.rows();
  for (const io::RowReader* r : {&strain, &kind, &particle, &sub, &force, &count})
    if (r->rows() != rows)
      throw bad_input(r->where() + " has " + std::to_string(r->rows()) + " rows, expected " + std::to_string(rows) +
                      " as /journal/step");
  std::vector<std::int64_t> step_v, particle_v;
  std::vector<double> strain_v, force_v;
  std::vector<std::uint8_t> kind_v;
  std::vector<std::int32_t> sub_v, count_v;
  std::vector<analysis::JournalEvent> events;
  for (hsize_t first = 0; first < rows; first += chunk_rows) {
    const hsize_t n = std::min<hsize_t>(chunk_rows, rows - first);
    step.read(first, n, step_v);
    strain.read(first, n, strain_v);
    kind.read(first, n, kind_v);
    particle.read(first, n, particle_v);
    sub.read(first, n, sub_v);
    force.read(first, n, force_v);
    count.read(first, n, count_v);
    events.resize(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < n; ++k) {
      if (kind_v[k] > 3)
        throw bad_input(kind.where() + ": row " + std::to_string(first + k) + " has kind " + std::to_string(kind_v[k]) +
                        ", expected 0 (created), 1 (broken), 2 (became strong) or 3 (became weak)");
      analysis::JournalEvent& e = events[k];
      e.step = step_v[k];
      e.strain = strain_v[k];
      e.kind = static_cast<analysis::JournalEventKind>(kind_v[k]);
      e.particle_i = particle_v[2 * k];
      e.particle_j = particle_v[2 * k + 1];
      e.subsphere_i = sub_v[2 * k];
      e.subsphere_j = sub_v[2 * k + 1];
      e.normal_force = force_v[k];
      e.contacts_i = count_v[2 * k];
      e.contacts_j = count_v[2 * k + 1];
    }
    consume(events);
  }
  return static_cast<std::size_t>(rows);
}

Mat3 strain_increment(const Snapshot& a, const Snapshot& b) { return b.cell * a.cell.inverse() - Mat3::Identity(); }

std::vector<Vec3> displacements(const Snapshot& a, const Snapshot& b) {
  const Mat3 inverse_a = a.cell.inverse(), inverse_b = b.cell.inverse();
  std::vector<Vec3> du(a.id.size());
  for (std::size_t i = 0; i < a.id.size(); ++i) {
    const std::uint32_t j = b.row(a.id[i]);
    const Vec3 jump = (inverse_b * b.position[j] - inverse_a * a.position[i]).array().round().matrix();
    du[i] = b.position[j] - b.cell * jump - a.position[i];
  }
  return du;
}

std::vector<Vec3> rotation_increments(const Snapshot& a, const Snapshot& b) {
  std::vector<Vec3> dtheta(a.id.size());
  for (std::size_t i = 0; i < a.id.size(); ++i) {
    Eigen::Quaterniond r = b.orientation[b.row(a.id[i])] * a.orientation[i].conjugate();
    if (r.w() < 0) r.coeffs() = -r.coeffs();
    const double s = r.vec().norm();
    dtheta[i] = s < 1e-300 ? Vec3::Zero() : Vec3(r.vec() * (2.0 * std::atan2(s, r.w()) / s));
  }
  return dtheta;
}

PairSteps pair_contact_steps(const Snapshot& a, const Snapshot& b, const MemberRadii& members,
                             analysis::RollingConvention rolling) {
  std::map<ContactKey, std::size_t> in_b;
  for (std::size_t k = 0; k < b.contacts.size(); ++k) in_b.emplace(key_of(b.contacts[k]), k);
  const std::vector<Vec3> du = displacements(a, b);
  const std::vector<Vec3> dtheta = rotation_increments(a, b);
  const Mat3 E = strain_increment(a, b);
  const Mat3 inverse_a = a.cell.inverse(), inverse_b = b.cell.inverse();
  PairSteps out;
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const SnapshotContact& ca = a.contacts[k];
    const auto found = in_b.find(key_of(ca));
    if (found == in_b.end()) {
      ++out.unmatched;
      continue;
    }
    const SnapshotContact& cb = b.contacts[found->second];
    const std::uint32_t p = a.row(ca.particle_id[0]), q = a.row(ca.particle_id[1]);
    analysis::ContactStep s;
    s.center_p = a.position[p];
    s.center_q = a.position[q];
    s.image_shift = a.cell * Vec3(ca.image[0], ca.image[1], ca.image[2]);
    s.radius_p = a.radius[p] * members.unit(ca.particle_id[0], ca.sub_sphere[0]);
    s.radius_q = a.radius[q] * members.unit(ca.particle_id[1], ca.sub_sphere[1]);
    s.du_p = du[p];
    s.du_q = du[q];
    s.dtheta_p = dtheta[p];
    s.dtheta_q = dtheta[q];
    s.contact_before = nearest_image(ca.point, a.position[p], a.cell, inverse_a);
    s.contact_after = nearest_image(cb.point, a.position[p] + du[p], b.cell, inverse_b);
    s.normal_before = ca.normal.normalized();
    s.normal_after = cb.normal.normalized();
    s.velocity_gradient = E;
    s.dt = 1.0;
    s.rolling = rolling;
    out.steps.push_back(s);
    out.contact_row.push_back(k);
  }
  return out;
}

analysis::ContactGraph snapshot_graph(const Snapshot& snapshot, std::span<const std::int64_t> node_ids) {
  std::unordered_map<std::int64_t, std::uint32_t> node_of;
  for (std::size_t k = 0; k < node_ids.size(); ++k) node_of.emplace(node_ids[k], static_cast<std::uint32_t>(k));
  std::vector<analysis::GraphContact> contacts;
  contacts.reserve(snapshot.contacts.size());
  for (const auto& c : snapshot.contacts) {
    const auto i = node_of.find(c.particle_id[0]), j = node_of.find(c.particle_id[1]);
    if (i == node_of.end() || j == node_of.end())
      throw bad_input("snapshot " + snapshot.info.name + ": contact of particle " +
                      std::to_string(i == node_of.end() ? c.particle_id[0] : c.particle_id[1]) +
                      ", which the reference snapshot does not have");
    if (i->second == j->second) continue;  // a particle touching its own image: not an edge of the graph
    contacts.push_back({i->second, j->second, c.normal_force, snapshot.branch(c)});
  }
  return analysis::ContactGraph::build(node_ids.size(), contacts);
}

}  // namespace graintrace::analysis_io
