// Crafted triax files for the analysis_io tests (triax_fixture.hpp).
#include "triax_fixture.hpp"

#include <cctype>
#include <cmath>
#include <map>

#include "graintrace/core/app.hpp"
#include "graintrace/io/particles.hpp"
#include "graintrace/io/provenance.hpp"
#include "graintrace/io/schema.hpp"

namespace graintrace::fixture {

namespace {

std::vector<double> rows_of(const Eigen::Matrix3d& m, bool transpose) {
  std::vector<double> v(9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v[static_cast<std::size_t>(3 * r + c)] = transpose ? m(c, r) : m(r, c);
  return v;
}

void write_journal(const io::Group& root, const TriaxFixture& f) {
  const io::Group j = root.create_group("journal");
  j.set_attribute("strong_check_interval", std::int64_t{1});
  const hsize_t e = f.events.size();
  std::vector<std::int64_t> step, pid;
  std::vector<double> strain, force, mean_force;
  std::vector<std::uint8_t> kind;
  std::vector<std::int32_t> sub, count;
  for (const auto& ev : f.events) {
    step.push_back(ev.step);
    strain.push_back(ev.strain);
    kind.push_back(ev.kind);
    pid.insert(pid.end(), {ev.i, ev.j});
    sub.insert(sub.end(), ev.sub_sphere.begin(), ev.sub_sphere.end());
    force.push_back(ev.normal_force);
    mean_force.push_back(1.0);
    count.insert(count.end(), ev.contact_count.begin(), ev.contact_count.end());
  }
  j.write("step", step, {e}, "");
  j.write("strain", strain, {e}, "1");
  j.write("kind", kind, {e}, "");
  j.write("particle_id", pid, {e, 2}, "");
  j.write("sub_sphere", sub, {e, 2}, "");
  j.write("normal_force", force, {e}, "N");
  j.write("mean_normal_force", mean_force, {e}, "N");
  j.write("contact_count", count, {e, 2}, "");
  const io::Group init = j.create_group("initial");
  const hsize_t n = f.initial.size();
  std::vector<std::int64_t> ipid;
  std::vector<std::int32_t> isub;
  std::vector<double> iforce;
  std::vector<std::uint8_t> strong;
  for (const auto& c : f.initial) {
    ipid.insert(ipid.end(), {c.i, c.j});
    isub.insert(isub.end(), c.sub_sphere.begin(), c.sub_sphere.end());
    iforce.push_back(c.normal_force);
    strong.push_back(c.strong ? 1 : 0);
  }
  init.write("particle_id", ipid, {n, 2}, "");
  init.write("sub_sphere", isub, {n, 2}, "");
  init.write("normal_force", iforce, {n}, "N");
  init.write("strong", strong, {n}, "");
}

void write_snapshot(const io::Group& parent, const FixtureSnapshot& s) {
  const io::Group g = parent.create_group(s.name);
  g.set_attribute("strain", s.strain);
  g.set_attribute("step", s.step);
  g.set_attribute("time", s.time);
  g.write("edges", rows_of(s.cell, true), {3, 3}, "m");
  g.write("velocity_gradient", rows_of(s.velocity_gradient, false), {3, 3}, "s-1");
  const hsize_t p = s.id.size();
  std::vector<double> position, orientation, zeros(3 * p, 0.0);
  for (std::size_t i = 0; i < p; ++i) {
    position.insert(position.end(), {s.position[i].x(), s.position[i].y(), s.position[i].z()});
    const Eigen::Quaterniond q = s.orientation.empty() ? Eigen::Quaterniond::Identity() : s.orientation[i];
    orientation.insert(orientation.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  g.write("id", s.id, {p}, "");
  g.write("radius", s.radius, {p}, "m");
  g.write("position", position, {p, 3}, "m");
  g.write("orientation", orientation, {p, 4}, "1");
  g.write("velocity", zeros, {p, 3}, "m s-1");
  g.write("angular_velocity", zeros, {p, 3}, "rad s-1");
  const hsize_t q = s.contacts.size();
  std::vector<std::int64_t> pid;
  std::vector<std::int32_t> sub, image;
  std::vector<double> normal, point, force, czeros(3 * q, 0.0);
  std::vector<std::uint8_t> sliding(q, 0);
  for (const auto& c : s.contacts) {
    pid.insert(pid.end(), {c.first, c.second});
    sub.insert(sub.end(), c.sub_sphere.begin(), c.sub_sphere.end());
    image.insert(image.end(), c.image.begin(), c.image.end());
    normal.insert(normal.end(), {c.normal.x(), c.normal.y(), c.normal.z()});
    point.insert(point.end(), {c.point.x(), c.point.y(), c.point.z()});
    force.push_back(c.normal_force);
  }
  g.write("contact_particle_id", pid, {q, 2}, "");
  g.write("contact_sub_sphere", sub, {q, 2}, "");
  g.write("contact_image", image, {q, 3}, "");
  g.write("contact_normal", normal, {q, 3}, "1");
  g.write("contact_point", point, {q, 3}, "m");
  g.write("contact_normal_force", force, {q}, "N");
  g.write("contact_tangential_force", czeros, {q, 3}, "N");
  g.write("contact_tangential_displacement", czeros, {q, 3}, "m");
  g.write("contact_sliding", sliding, {q}, "");
}


// The paths of a rule: itself, or with its one "/*" expanded over the groups present.
std::vector<std::pair<std::string, std::string>> expand(const io::Group& root, const std::string& path) {
  const auto star = path.find("/*");
  if (star == std::string::npos) return {{path, ""}};
  const std::string parent = path.substr(0, star), rest = path.substr(star + 2);
  std::vector<std::pair<std::string, std::string>> out;
  if (!root.has(parent)) return out;
  for (const auto& child : root.open_group(parent).children())
    if (!root.is_dataset(parent + "/" + child)) out.push_back({parent + "/" + child + rest, parent + "/" + child});
  return out;
}

io::Group ensure_group(const io::Group& root, const std::string& path) {
  std::string partial;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string name = path.substr(start, end - start);
    const std::string next = partial + "/" + name;
    if (!root.has(next)) {
      if (partial.empty()) (void)root.create_group(name);
      else (void)root.open_group(partial).create_group(name);
    }
    partial = next;
    start = end + 1;
  }
  return root.open_group(path);
}

// Whatever the schema asks for that the fixture did not write (groups, attributes, datasets
// such as /series or the state's /contacts), zero-filled with sizes bound by what is there,
// so the fixture stays valid while the schema grows.
void fill_the_rest(const io::Group& root) {
  const io::Schema& kind = io::schema("graintrace.triax");
  for (const auto& rule : kind.groups) {
    if (!rule.required) continue;
    for (const auto& [path, instance] : expand(root, rule.path)) {
      const io::Group g = path == "/" ? root.open_group("/") : ensure_group(root, path);
      for (const auto& a : rule.attributes) {
        if (!a.required || g.has_attribute(a.name)) continue;
        if (a.dtype == io::Dtype::string && !a.shape.empty()) g.set_attribute(a.name, std::vector<std::string>(3, ""));
        else if (a.dtype == io::Dtype::string) g.set_attribute(a.name, std::string());
        else if (a.dtype == io::Dtype::float64) g.set_attribute(a.name, 0.0);
        else g.set_attribute(a.name, std::int64_t{0});
      }
    }
  }
  std::map<std::string, hsize_t> bound;
  auto key = [](const std::string& symbol, const std::string& instance) {
    return symbol.back() == '*' ? symbol + instance : symbol;
  };
  for (const auto& rule : kind.datasets)
    for (const auto& [path, instance] : expand(root, rule.path))
      if (root.is_dataset(path)) {
        const io::Shape shape = root.dataset_shape(path);
        for (std::size_t k = 0; k < shape.size() && k < rule.shape.size(); ++k) bound[key(rule.shape[k], instance)] = shape[k];
      }
  for (const auto& rule : kind.datasets) {
    if (!rule.required) continue;
    for (const auto& [path, instance] : expand(root, rule.path)) {
      if (root.has(path)) continue;
      io::Shape shape;
      for (const auto& symbol : rule.shape) {
        if (std::isdigit(static_cast<unsigned char>(symbol.front()))) shape.push_back(std::stoull(symbol));
        else shape.push_back(bound.emplace(key(symbol, instance), 0).first->second);
      }
      hsize_t count = 1;
      for (auto d : shape) count *= d;
      const auto slash = path.rfind('/');
      const io::Group parent = slash == 0 ? root.open_group("/") : ensure_group(root, path.substr(0, slash));
      const std::string name = path.substr(slash + 1);
      switch (rule.dtype) {
        case io::Dtype::float64: parent.write(name, std::vector<double>(count, 0.0), shape, rule.unit); break;
        case io::Dtype::int64: parent.write(name, std::vector<std::int64_t>(count, 0), shape, rule.unit); break;
        case io::Dtype::int32: parent.write(name, std::vector<std::int32_t>(count, 0), shape, rule.unit); break;
        case io::Dtype::uint8: parent.write(name, std::vector<std::uint8_t>(count, 0), shape, rule.unit); break;
        case io::Dtype::string: parent.write_strings(name, std::vector<std::string>(count, ""), rule.unit); break;
      }
    }
  }
}

}  // namespace

std::vector<FixtureMember> octahedral_members(double core, double satellite, double offset) {
  std::vector<FixtureMember> m{{0, 0, 0, core}};
  for (std::size_t axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      FixtureMember s{0, 0, 0, satellite};
      s[axis] = sign * offset;
      m.push_back(s);
    }
  return m;
}

void write_triax(const std::filesystem::path& path, const TriaxFixture& f) {
  io::File file = io::File::create(path);
  const io::Group root = file.root();
  io::stamp(root, io::schema("graintrace.triax"), "triax_fixture", "test");
  io::ParticleData particles;
  particles.shapes = io::ShapeTable::single_sphere();
  if (!f.cluster.empty()) {
    particles.shapes.name.push_back("cluster");
    for (const auto& m : f.cluster) {
      particles.shapes.sphere_center.insert(particles.shapes.sphere_center.end(), {m[0], m[1], m[2]});
      particles.shapes.sphere_radius.push_back(m[3]);
    }
    particles.shapes.sphere_offset.push_back(static_cast<std::int64_t>(particles.shapes.sphere_radius.size()));
  }
  particles.resize(f.particles);
  if (!f.cluster.empty()) particles.species.assign(f.particles, 1);
  for (std::size_t i = 0; i < f.particles; ++i) {
    particles.id[i] = static_cast<std::int64_t>(i);
    particles.radius[i] = 0.5;
    particles.mass[i] = 1.0;
    particles.position[3 * i] = 0.1 * static_cast<double>(i);
  }
  const double h11 = f.box * std::exp(f.final_strain);
  particles.cell = {h11, 0, 0, 0, f.box, 0, 0, 0, f.box};
  particles.density = 2650;
  io::write_particles(root, particles);
  const io::Group sim = root.create_group("simulation");
  sim.set_attribute("step", std::int64_t{1000});
  sim.set_attribute("time", 1.0);
  sim.set_attribute("stage", std::string("triax"));
  sim.set_attribute("contact_model", std::string("linear"));
  const io::Group cell = root.create_group("cell");
  cell.write("velocity_gradient", std::vector<double>(9, 0.0), {3, 3}, "s-1");
  cell.write("reference_edges", std::vector<double>{f.box, 0, 0, 0, f.box, 0, 0, 0, f.box}, {3, 3}, "m");
  root.create_group("series").set_attribute("interval", std::int64_t{100});
  write_journal(root, f);
  const io::Group snapshots = root.create_group("snapshots");
  snapshots.set_attribute("count", static_cast<std::int64_t>(f.snapshots.size()));
  for (const auto& s : f.snapshots) write_snapshot(snapshots, s);
  if (!f.tracks.empty()) {
    const io::Group tracks = root.create_group("tracks");
    tracks.set_attribute("count", static_cast<std::int64_t>(f.tracks.size()));
    tracks.set_attribute("track_count", static_cast<std::int64_t>(f.tracks.size()));
    tracks.set_attribute("interval", std::int64_t{10});
    tracks.set_attribute("window", std::vector<double>{0.0, 1.0});
    for (std::size_t k = 0; k < f.tracks.size(); ++k) {
      const FixtureTrack& t = f.tracks[k];
      const io::Group g = tracks.create_group(std::to_string(k));
      g.set_attribute("particle_id", std::vector<std::int64_t>{t.particle_id[0], t.particle_id[1]});
      g.set_attribute("radius", std::vector<double>{t.radius[0], t.radius[1]});
      g.set_attribute("created_step", std::int64_t{0});
      g.set_attribute("created_strain", t.created_strain);
      g.set_attribute("ended_step", static_cast<std::int64_t>(10 * t.strain.size()));
      g.set_attribute("ended_strain", t.ended_strain);
      g.set_attribute("censored", static_cast<std::int64_t>(t.censored ? 1 : 0));
      const hsize_t n = t.strain.size();
      std::vector<std::int64_t> step;
      std::vector<double> contact, body, normal, overlap, force, tangential, position, orientation, du, dtheta;
      auto push = [](std::vector<double>& out, const Eigen::Vector3d& v) { out.insert(out.end(), {v.x(), v.y(), v.z()}); };
      for (std::size_t s = 0; s < n; ++s) {
        step.push_back(static_cast<std::int64_t>(10 * s));
        push(contact, t.position[s][0] + t.orientation[s][0] * t.body_point[s][0]);
        push(normal, t.normal[s]);
        overlap.push_back(1e-3);
        force.push_back(1.0);
        push(tangential, Eigen::Vector3d::Zero());
        for (std::size_t j = 0; j < 2; ++j) {
          push(body, t.body_point[s][j]);
          push(position, t.position[s][j]);
          push(du, t.displacement_increment[s][j]);
          push(dtheta, t.rotation_increment[s][j]);
          const auto& q = t.orientation[s][j];
          orientation.insert(orientation.end(), {q.w(), q.x(), q.y(), q.z()});
        }
      }
      g.write("step", step, {n}, "");
      g.write("strain", t.strain, {n}, "1");
      g.write("contact_point", contact, {n, 3}, "m");
      g.write("body_point", body, {n, 2, 3}, "m");
      g.write("normal", normal, {n, 3}, "1");
      g.write("overlap", overlap, {n}, "m");
      g.write("contact_radius", t.contact_radius, {n}, "m");
      g.write("normal_force", force, {n}, "N");
      g.write("tangential_force", tangential, {n, 3}, "N");
      g.write("sliding", t.sliding, {n}, "");
      g.write("position", position, {n, 2, 3}, "m");
      g.write("orientation", orientation, {n, 2, 4}, "1");
      g.write("displacement_increment", du, {n, 2, 3}, "m");
      g.write("rotation_increment", dtheta, {n, 2, 3}, "rad");
    }
  }
  Provenance provenance;
  provenance.program = "triax_fixture";
  provenance.version = "test";
  io::write_provenance(root, provenance, 0.0);
  fill_the_rest(root);
  if (!f.omit.empty()) H5Ldelete(root.id(), f.omit.c_str(), H5P_DEFAULT);
  file.close();
}

}  // namespace graintrace::fixture
