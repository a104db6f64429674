// Diagnostics of a System (see diagnostics.hpp).
#include <graintrace/contact/registry.hpp>
#include <graintrace/core/median.hpp>
#include <graintrace/dem/diagnostics.hpp>
#include <graintrace/dem/rigid_body.hpp>
#include <graintrace/geom/shape.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace graintrace::dem {

namespace {
/// Body-centre branch of pair pr (clusters: between the members' bodies).
Vec3 branch_of(const System& s, const MemberLayout& m, std::size_t pr) {
  const ContactStore& c = s.contacts;
  const auto i = static_cast<std::size_t>(m.body[static_cast<std::size_t>(c.first[pr])]);
  const auto j = static_cast<std::size_t>(m.body[static_cast<std::size_t>(c.second[pr])]);
  return s.particles.position[j] + s.cell.image_offset(image_shift(c.image[pr])) - s.particles.position[i];
}
}  // namespace

contact::ElasticEnergy elastic_energy(const System& system) {
  const std::size_t index = contact::find_model(system.law.model);
  return contact::dispatch_model(index, [&]<class Model>(Model) {
    const auto constants = Model::prepare(system.law);
    contact::ElasticEnergy total;
    typename Model::template History<double> h;
    const ContactStore& c = system.contacts;
    const MemberLayout members = member_layout(system);
    for (std::size_t pr = 0; pr < c.size(); ++pr) {
      if (!c.touching(pr)) continue;
      const double ri = members.radius[static_cast<std::size_t>(c.first[pr])];
      const double rj = members.radius[static_cast<std::size_t>(c.second[pr])];
      std::copy_n(c.history_of(pr), c.history_width(), reinterpret_cast<double*>(&h));
      const contact::ElasticEnergy e = Model::elastic_energy(constants, h, c.overlap[pr], ri * rj / (ri + rj));
      total.normal += e.normal;
      total.tangential += e.tangential;
    }
    return total;
  });
}

Mat3 contact_stress(const System& system) {
  Mat3 sum = Mat3::Zero();
  const ContactStore& c = system.contacts;
  const MemberLayout members = member_layout(system);
  for (std::size_t pr = 0; pr < c.size(); ++pr) {
    if (c.touching(pr)) sum += branch_of(system, members, pr) * c.force[pr].transpose();
  }
  return sum / system.cell.volume();
}

Mat3 kinetic_stress(const System& system) {
  Mat3 sum = Mat3::Zero();
  const Particles& p = system.particles;
  for (std::size_t b = 0; b < p.size(); ++b) sum += p.mass[b] * (p.velocity[b] * p.velocity[b].transpose());
  return sum / system.cell.volume();
}

std::vector<std::uint8_t> find_rattlers(const System& system, int min_contacts) {
  const ContactStore& c = system.contacts;
  const std::size_t n = system.particles.size();
  std::vector<std::uint8_t> rattler(n, 0);
  std::vector<int> count(n, 0);
  const MemberLayout members = member_layout(system);
  bool changed = true;
  while (changed) {
    changed = false;
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t pr = 0; pr < c.size(); ++pr) {
      if (!c.touching(pr)) continue;
      const auto i = static_cast<std::size_t>(members.body[static_cast<std::size_t>(c.first[pr])]);
      const auto j = static_cast<std::size_t>(members.body[static_cast<std::size_t>(c.second[pr])]);
      if (rattler[i] || rattler[j]) continue;
      ++count[i];
      ++count[j];
    }
    for (std::size_t b = 0; b < n; ++b) {
      if (!rattler[b] && count[b] < min_contacts) {
        rattler[b] = 1;
        changed = true;
      }
    }
  }
  return rattler;
}

double mass_median_diameter(const Particles& particles) {
  std::vector<double> diameters(particles.size());
  for (std::size_t b = 0; b < particles.size(); ++b) diameters[b] = 2.0 * particles.radius[b];
  return weighted_median(diameters, particles.mass);
}

double inertial_number(double shear_rate, double pressure, double d50, double density) {
  if (!(pressure > 0.0) || !(d50 > 0.0)) return 0.0;
  const double mass = geom::sphere_mass(0.5 * d50, density);
  return shear_rate * std::sqrt(mass / (pressure * d50));
}

Diagnostics compute_diagnostics(const System& system, const DiagnosticsOptions& options) {
  Diagnostics d;
  const Particles& p = system.particles;
  const ContactStore& c = system.contacts;
  const std::size_t n = p.size();
  d.step = system.step;
  d.time = system.time;
  d.volume = system.cell.volume();
  d.contact_stress = contact_stress(system);
  d.kinetic_stress = kinetic_stress(system);
  d.stress = d.contact_stress + d.kinetic_stress;
  d.pressure = d.stress.trace() / 3.0;
  d.deviator_stress = d.stress(0, 0) - 0.5 * (d.stress(1, 1) + d.stress(2, 2));

  const bool spheres = system.shapes.spheres_only();
  for (std::size_t b = 0; b < n; ++b) {
    if (spheres) {
      d.solid_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[b], 3);
      d.rotational_kinetic_energy += 0.5 * p.inertia[b] * p.angular_velocity[b].squaredNorm();
    } else {
      // The union's volume and principal moments (scaled by the body's own mass).
      const geom::BodyShape& shape = system.shapes.body(p.species[b]);
      d.solid_volume += shape.volume * std::pow(p.radius[b], 3);
      const Vec3 moments = shape.principal_moments * (p.mass[b] / shape.volume * p.radius[b] * p.radius[b]);
      d.rotational_kinetic_energy += rigid::rotational_energy(p.orientation[b], moments, p.angular_velocity[b]);
    }
    d.translational_kinetic_energy += 0.5 * p.mass[b] * p.velocity[b].squaredNorm();
  }
  d.solid_fraction = d.solid_volume / d.volume;
  d.void_ratio = (d.volume - d.solid_volume) / d.solid_volume;

  double contact_force_sum = 0.0;
  for (std::size_t pr = 0; pr < c.size(); ++pr) {
    if (!c.touching(pr)) continue;
    ++d.contact_count;
    if (c.flags[pr] & k_sliding) ++d.sliding_count;
    contact_force_sum += c.force[pr].norm();
  }
  d.coordination = n > 0 ? 2.0 * static_cast<double>(d.contact_count) / static_cast<double>(n) : 0.0;
  d.sliding_fraction = d.contact_count > 0 ? static_cast<double>(d.sliding_count) / static_cast<double>(d.contact_count) : 0.0;
  d.mean_contact_force = d.contact_count > 0 ? contact_force_sum / static_cast<double>(d.contact_count) : 0.0;

  const std::vector<std::uint8_t> rattler = find_rattlers(system, options.rattler_min_contacts);
  std::int64_t kept_contacts = 0;
  const MemberLayout members = member_layout(system);
  for (std::size_t pr = 0; pr < c.size(); ++pr) {
    if (c.touching(pr) && !rattler[static_cast<std::size_t>(members.body[static_cast<std::size_t>(c.first[pr])])] &&
        !rattler[static_cast<std::size_t>(members.body[static_cast<std::size_t>(c.second[pr])])]) {
      ++kept_contacts;
    }
  }
  double unbalanced_sum = 0.0;
  std::int64_t kept = 0;
  for (std::size_t b = 0; b < n; ++b) {
    if (rattler[b]) {
      ++d.rattler_count;
    } else {
      ++kept;
      unbalanced_sum += p.force[b].norm();
    }
  }
  d.coordination_no_rattlers = kept > 0 ? 2.0 * static_cast<double>(kept_contacts) / static_cast<double>(kept) : 0.0;
  d.mean_unbalanced_force = kept > 0 ? unbalanced_sum / static_cast<double>(kept) : 0.0;
  d.unbalanced_force_ratio = d.mean_contact_force > 0.0 ? d.mean_unbalanced_force / d.mean_contact_force : 0.0;

  const contact::ElasticEnergy e = elastic_energy(system);
  d.normal_elastic_energy = e.normal;
  d.tangential_elastic_energy = e.tangential;
  const EnergyLedger& ledger = system.energy;
  d.boundary_work = ledger.boundary_work;
  d.friction_work = ledger.friction_work;
  d.damping_work = ledger.damping_work + ledger.local_damping_work + ledger.body_damping_work;
  d.rescale_work = ledger.rescale_work;
  const double kinetic = d.translational_kinetic_energy + d.rotational_kinetic_energy;
  const double elastic = e.normal + e.tangential;
  d.energy_balance_error = ledger.initial_energy + ledger.boundary_work - (kinetic + elastic + d.friction_work + d.damping_work + d.rescale_work);
  const double scale = std::max(std::abs(ledger.initial_energy) + std::abs(ledger.boundary_work), elastic);
  d.relative_energy_error = scale > 0.0 ? d.energy_balance_error / scale : 0.0;
  d.kinetic_to_elastic = elastic > 0.0 ? kinetic / elastic : 0.0;

  if (n > 0) {
    d.median_diameter = mass_median_diameter(p);
    const Mat3& l = system.cell.velocity_gradient();
    d.inertial_number = inertial_number(std::abs(l(0, 0) - l(2, 2)), d.pressure, d.median_diameter, system.density);
  }
  return d;
}

}  // namespace graintrace::dem
