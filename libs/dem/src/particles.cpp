// Particle arrays and the contact store's bookkeeping (see particles.hpp, contact_store.hpp).
#include <graintrace/dem/contact_store.hpp>
#include <graintrace/dem/particles.hpp>

#include <algorithm>

namespace graintrace::dem {

std::size_t Particles::add(std::int64_t particle_id, double particle_radius, double particle_mass,
                           double particle_inertia, const Vec3& particle_position, std::int32_t particle_species) {
  id.push_back(particle_id);
  species.push_back(particle_species);
  radius.push_back(particle_radius);
  mass.push_back(particle_mass);
  inertia.push_back(particle_inertia);
  position.push_back(particle_position);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  orientation.push_back(Quat::Identity());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  return id.size() - 1;
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::int32_t>& order) {
  std::vector<T> out;
  out.reserve(v.size());
  for (std::int32_t k : order) out.push_back(v[static_cast<std::size_t>(k)]);
  v.swap(out);
}
}  // namespace

void Particles::permute(const std::vector<std::int32_t>& order) {
  apply_order(id, order);
  apply_order(species, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inertia, order);
  apply_order(position, order);
  apply_order(velocity, order);
  apply_order(angular_velocity, order);
  apply_order(orientation, order);
  apply_order(force, order);
  apply_order(torque, order);
}

void ContactStore::set_history_layout(std::span<const contact::HistoryField> fields) {
  clear();
  history_fields_ = fields;
  history_fields_width_ = contact::history_width(fields);
}

void ContactStore::clear() {
  resize(0);
  first_begin.clear();
  second_begin.clear();
  second_pairs.clear();
}

void ContactStore::resize(std::size_t n) {
  first.resize(n, 0);
  second.resize(n, 0);
  image.resize(n, image_index(0, 0, 0));
  normal.resize(n, geom::Vec3::Zero());
  overlap.resize(n, 0.0);
  history.resize(n * history_fields_width_, 0.0);
  force.resize(n, geom::Vec3::Zero());
  torque_first.resize(n, geom::Vec3::Zero());
  torque_second.resize(n, geom::Vec3::Zero());
  normal_force.resize(n, 0.0);
  normal_stiffness.resize(n, 0.0);
  flags.resize(n, 0);
}

void ContactStore::copy_state(const ContactStore& from, std::size_t o, std::size_t k) {
  normal[k] = from.normal[o];
  overlap[k] = from.overlap[o];
  std::copy_n(from.history_of(o), history_fields_width_, history_of(k));
  force[k] = from.force[o];
  torque_first[k] = from.torque_first[o];
  torque_second[k] = from.torque_second[o];
  normal_force[k] = from.normal_force[o];
  normal_stiffness[k] = from.normal_stiffness[o];
  flags[k] = from.flags[o];
}

void ContactStore::reverse(std::size_t k) {
  normal[k] = -normal[k];
  force[k] = -force[k];
  std::swap(torque_first[k], torque_second[k]);
  const geom::Vec3i shift = image_shift(image[k]);
  image[k] = image_index(-shift[0], -shift[1], -shift[2]);
  double* h = history_of(k);
  for (const contact::HistoryField& f : history_fields_) {
    if (f.odd) {
      for (int c = 0; c < f.width; ++c) h[c] = -h[c];
    }
    h += f.width;
  }
}

}  // namespace graintrace::dem
