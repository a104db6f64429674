// System helpers: the contact law, adding spheres, exporting the touching contacts by stable
// id and seeding contacts from records (see system.hpp).
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/dem/system.hpp>

#include <algorithm>
#include <numeric>
#include <unordered_map>

namespace graintrace::dem {

void System::set_law(contact::ContactLaw new_law) {
  const std::size_t index = contact::find_model(new_law.model);
  law = std::move(new_law);
  contacts.set_history_layout(contact::k_models[index].history);
}

std::size_t System::add_sphere(std::int64_t particle_id, double radius, const Vec3& position) {
  return particles.add(particle_id, radius, geom::sphere_mass(radius, density), geom::sphere_inertia(radius, density),
                       position, 0);
}

std::size_t System::add_particle(std::int64_t particle_id, std::int32_t species, double size, const Vec3& position,
                                 const Quat& orientation) {
  if (species < 0 || species >= shapes.size()) {
    throw bad_input("system: particle id " + std::to_string(particle_id) + " has shape index " + std::to_string(species) +
                    ", the shape table holds " + std::to_string(shapes.size()));
  }
  const geom::MassProperties mp = geom::mass_properties(shapes.body(species), size, density);
  const std::size_t row = particles.add(particle_id, size, mp.mass, mp.inertia.sum() / 3.0, position, species);
  particles.orientation[row] = orientation.normalized();
  return row;
}

MemberLayout member_layout(const System& system) {
  const Particles& p = system.particles;
  MemberLayout m;
  m.begin.resize(p.size() + 1, 0);
  for (std::size_t b = 0; b < p.size(); ++b) {
    const geom::BodyShape& shape = system.shapes.body(p.species[b]);
    m.begin[b] = static_cast<std::int32_t>(m.body.size());
    for (std::size_t k = 0; k < shape.members.size(); ++k) {
      m.body.push_back(static_cast<std::int32_t>(b));
      m.index.push_back(static_cast<std::int32_t>(k));
      m.radius.push_back(shape.members[k].radius * p.radius[b]);
      m.offset.push_back(shape.members[k].centre * p.radius[b]);
    }
  }
  m.begin[p.size()] = static_cast<std::int32_t>(m.body.size());
  return m;
}

std::vector<Vec3> member_positions(const System& system, const MemberLayout& layout) {
  std::vector<Vec3> x(layout.size());
  for (std::size_t k = 0; k < layout.size(); ++k) {
    const auto b = static_cast<std::size_t>(layout.body[k]);
    x[k] = system.particles.position[b] + system.particles.orientation[b] * layout.offset[k];
  }
  return x;
}

namespace {

/// Negate the odd fields of a history record (the pair's roles exchanged).
void reverse_record(std::span<const contact::HistoryField> fields, double* h) {
  for (const contact::HistoryField& f : fields) {
    if (f.odd) {
      for (int c = 0; c < f.width; ++c) h[c] = -h[c];
    }
    h += f.width;
  }
}

}  // namespace

std::vector<ContactRecord> contact_records(const System& system) {
  const std::size_t index = contact::find_model(system.law.model);
  return contact::dispatch_model(index, [&]<class Model>(Model) {
    using History = typename Model::template History<double>;
    const auto constants = Model::prepare(system.law);
    const ContactStore& c = system.contacts;
    const Particles& p = system.particles;
    const MemberLayout members = member_layout(system);
    const std::size_t width = c.history_width();
    std::vector<ContactRecord> records;
    for (std::size_t pr = 0; pr < c.size(); ++pr) {
      if (!c.touching(pr)) continue;
      const auto mi = static_cast<std::size_t>(c.first[pr]);
      const auto mj = static_cast<std::size_t>(c.second[pr]);
      const auto i = static_cast<std::size_t>(members.body[mi]);
      const auto j = static_cast<std::size_t>(members.body[mj]);
      ContactRecord r;
      r.first_sub = members.index[mi];
      r.second_sub = members.index[mj];
      Vec3i image = image_shift(c.image[pr]);
      r.branch = p.position[j] + system.cell.image_offset(image) - p.position[i];
      r.normal = c.normal[pr];
      r.overlap = c.overlap[pr];
      r.normal_force = c.normal_force[pr];
      r.force = c.force[pr];
      r.history.assign(c.history_of(pr), c.history_of(pr) + width);
      History h;
      std::copy_n(c.history_of(pr), width, reinterpret_cast<double*>(&h));
      r.tangential_force = Model::tangential_force(h);
      const double ri = members.radius[mi];
      const double rj = members.radius[mj];
      const double reff = ri * rj / (ri + rj);
      const double kt = Model::tangential_stiffness(constants, r.overlap, reff);
      r.tangential_displacement = kt > 0.0 ? Vec3(-r.tangential_force / kt) : Vec3(Vec3::Zero());
      r.sliding = (c.flags[pr] & k_sliding) != 0;
      r.first_id = p.id[i];
      r.second_id = p.id[j];
      if (r.first_id > r.second_id) {
        std::swap(r.first_id, r.second_id);
        std::swap(r.first_sub, r.second_sub);
        image = -image;
        r.branch = -r.branch;
        r.normal = -r.normal;
        r.force = -r.force;
        r.tangential_force = -r.tangential_force;
        r.tangential_displacement = -r.tangential_displacement;
        reverse_record(c.history_fields(), r.history.data());
      }
      r.image = image;
      records.push_back(std::move(r));
    }
    std::sort(records.begin(), records.end(), [](const ContactRecord& a, const ContactRecord& b) {
      if (a.first_id != b.first_id) return a.first_id < b.first_id;
      if (a.second_id != b.second_id) return a.second_id < b.second_id;
      return a.first_sub != b.first_sub ? a.first_sub < b.first_sub : a.second_sub < b.second_sub;
    });
    return records;
  });
}

void restore_contacts(System& system, const std::vector<ContactRecord>& records) {
  const std::size_t index = contact::find_model(system.law.model);
  const Particles& p = system.particles;
  std::unordered_map<std::int64_t, std::int32_t> row;
  for (std::size_t b = 0; b < p.size(); ++b) row[p.id[b]] = static_cast<std::int32_t>(b);
  const MemberLayout members = member_layout(system);
  // Member row of (body row, sub-sphere index), or -1 when the shape has no such member.
  const auto member_row = [&](std::int32_t body, std::int32_t sub) {
    const auto b = static_cast<std::size_t>(body);
    return sub >= 0 && sub < members.begin[b + 1] - members.begin[b] ? members.begin[b] + sub : -1;
  };
  ContactStore c;
  c.set_history_layout(contact::k_models[index].history);
  const std::size_t width = c.history_width();
  c.resize(records.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    const ContactRecord& r = records[k];
    const auto fi = row.find(r.first_id);
    const auto fj = row.find(r.second_id);
    if (fi == row.end() || fj == row.end()) {
      throw bad_input("contact history: contact (" + std::to_string(r.first_id) + ", " + std::to_string(r.second_id) +
                      ") names a particle id that is not in the system");
    }
    if (r.history.size() != width) {
      throw bad_input("contact history: contact (" + std::to_string(r.first_id) + ", " + std::to_string(r.second_id) +
                      ") holds " + std::to_string(r.history.size()) + " history values, model '" + system.law.model +
                      "' needs " + std::to_string(width));
    }
    std::int32_t i = member_row(fi->second, r.first_sub);
    std::int32_t j = member_row(fj->second, r.second_sub);
    if (i < 0 || j < 0 || fi->second == fj->second) {
      throw bad_input("contact history: contact (" + std::to_string(r.first_id) + ", " + std::to_string(r.second_id) +
                      ") names sub-spheres (" + std::to_string(r.first_sub) + ", " + std::to_string(r.second_sub) +
                      ") that the particles' shapes do not have, or joins a particle to itself");
    }
    c.first[k] = i;
    c.second[k] = j;
    c.normal[k] = r.normal;
    c.overlap[k] = r.overlap;
    std::copy(r.history.begin(), r.history.end(), c.history_of(k));
    c.force[k] = r.force;
    c.flags[k] = k_touching | (r.sliding ? k_sliding : 0);
    c.normal_force[k] = r.normal_force;
    c.image[k] = image_index(r.image[0], r.image[1], r.image[2]);
    if (i > j) {
      std::swap(c.first[k], c.second[k]);
      c.reverse(k);
    }
  }
  std::vector<std::int32_t> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    const auto ua = static_cast<std::size_t>(a);
    const auto ub = static_cast<std::size_t>(b);
    return c.first[ua] != c.first[ub] ? c.first[ua] < c.first[ub] : c.second[ua] < c.second[ub];
  });
  ContactStore sorted;
  sorted.set_history_layout(c.history_fields());
  sorted.resize(c.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto o = static_cast<std::size_t>(order[k]);
    sorted.first[k] = c.first[o];
    sorted.second[k] = c.second[o];
    sorted.image[k] = c.image[o];
    sorted.copy_state(c, o, k);
  }
  system.contacts = std::move(sorted);
}

}  // namespace graintrace::dem
