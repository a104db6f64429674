// Particle arrays and the contact store's bookkeeping (see particles.hpp, contact_store.hpp).
#include <graintrace/dem/contact_store.hpp>
#include <graintrace/dem/particles.hpp>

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

void ContactStore::clear() { resize(0); first_begin.clear(); second_begin.clear(); second_pairs.clear(); }

void ContactStore::resize(std::size_t n) {
  first.resize(n, 0);
  second.resize(n, 0);
  image.resize(n, image_index(0, 0, 0));
  history.resize(n);
  force.resize(n, geom::Vec3::Zero());
  torque_first.resize(n, geom::Vec3::Zero());
  torque_second.resize(n, geom::Vec3::Zero());
  normal_force.resize(n, 0.0);
  flags.resize(n, 0);
}

}  // namespace graintrace::dem
