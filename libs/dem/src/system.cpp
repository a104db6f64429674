// System helpers: adding spheres, exporting the touching contacts by stable id and seeding
// contact history from records (see system.hpp).
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/error.hpp>
#include <graintrace/dem/system.hpp>

#include <algorithm>
#include <numeric>
#include <unordered_map>

namespace graintrace::dem {

std::size_t System::add_sphere(std::int64_t particle_id, double radius, const Vec3& position) {
  const double density = contact_params.material.density;
  return particles.add(particle_id, radius, geom::sphere_mass(radius, density), geom::sphere_inertia(radius, density),
                       position, 0);
}

std::vector<ContactRecord> contact_records(const System& system) {
  const std::size_t index = contact::find_model(system.model);
  return contact::dispatch_model(index, [&]<class Model>(Model) {
    const auto constants = Model::prepare(system.contact_params);
    const ContactStore& c = system.contacts;
    const Particles& p = system.particles;
    std::vector<ContactRecord> records;
    for (std::size_t pr = 0; pr < c.size(); ++pr) {
      if (!c.touching(pr)) continue;
      const auto i = static_cast<std::size_t>(c.first[pr]);
      const auto j = static_cast<std::size_t>(c.second[pr]);
      ContactRecord r;
      Vec3i image = image_shift(c.image[pr]);
      r.branch = p.position[j] + system.cell.image_offset(image) - p.position[i];
      r.normal = c.history[pr].normal;
      r.overlap = c.history[pr].overlap;
      r.normal_force = c.normal_force[pr];
      r.force = c.force[pr];
      r.tangential_force = c.history[pr].tangential_force;
      const double reff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double kt = Model::tangential_stiffness(constants, r.overlap, reff);
      r.tangential_displacement = kt > 0.0 ? Vec3(-r.tangential_force / kt) : Vec3(Vec3::Zero());
      r.sliding = (c.flags[pr] & k_sliding) != 0;
      r.first_id = p.id[i];
      r.second_id = p.id[j];
      if (r.first_id > r.second_id) {
        std::swap(r.first_id, r.second_id);
        image = -image;
        r.branch = -r.branch;
        r.normal = -r.normal;
        r.force = -r.force;
        r.tangential_force = -r.tangential_force;
        r.tangential_displacement = -r.tangential_displacement;
      }
      r.image = image;
      records.push_back(r);
    }
    std::sort(records.begin(), records.end(), [](const ContactRecord& a, const ContactRecord& b) {
      return a.first_id != b.first_id ? a.first_id < b.first_id : a.second_id < b.second_id;
    });
    return records;
  });
}

void restore_contacts(System& system, const std::vector<ContactRecord>& records, bool use_force) {
  const std::size_t index = contact::find_model(system.model);
  contact::dispatch_model(index, [&]<class Model>(Model) {
    const auto constants = Model::prepare(system.contact_params);
    const Particles& p = system.particles;
    std::unordered_map<std::int64_t, std::int32_t> row;
    for (std::size_t b = 0; b < p.size(); ++b) row[p.id[b]] = static_cast<std::int32_t>(b);
    ContactStore& c = system.contacts;
    c.clear();
    c.resize(records.size());
    for (std::size_t k = 0; k < records.size(); ++k) {
      const ContactRecord& r = records[k];
      const auto fi = row.find(r.first_id);
      const auto fj = row.find(r.second_id);
      if (fi == row.end() || fj == row.end()) {
        throw bad_input("contact history: contact (" + std::to_string(r.first_id) + ", " + std::to_string(r.second_id) +
                        ") names a particle id that is not in the system");
      }
      std::int32_t i = fi->second;
      std::int32_t j = fj->second;
      double sign = 1.0;
      if (i > j) {
        std::swap(i, j);
        sign = -1.0;
      }
      const double ri = p.radius[static_cast<std::size_t>(i)];
      const double rj = p.radius[static_cast<std::size_t>(j)];
      const double kt = Model::tangential_stiffness(constants, r.overlap, ri * rj / (ri + rj));
      c.first[k] = i;
      c.second[k] = j;
      c.history[k].normal = sign * r.normal;
      c.history[k].overlap = r.overlap;
      c.history[k].tangential_force = sign * (use_force ? r.tangential_force : Vec3(-kt * r.tangential_displacement));
      c.flags[k] = k_touching | (r.sliding ? k_sliding : 0);
      c.normal_force[k] = r.normal_force;
    }
    std::vector<std::int32_t> order(c.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
      const auto ua = static_cast<std::size_t>(a);
      const auto ub = static_cast<std::size_t>(b);
      return c.first[ua] != c.first[ub] ? c.first[ua] < c.first[ub] : c.second[ua] < c.second[ub];
    });
    ContactStore sorted;
    sorted.resize(c.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const auto o = static_cast<std::size_t>(order[k]);
      sorted.first[k] = c.first[o];
      sorted.second[k] = c.second[o];
      sorted.history[k] = c.history[o];
      sorted.flags[k] = c.flags[o];
      sorted.normal_force[k] = c.normal_force[o];
    }
    c = std::move(sorted);
  });
}

}  // namespace graintrace::dem
