// Diagnostics computable at any step from a System: stress (contact and kinetic parts,
// compression-positive), p and q, void ratio, coordination with and without rattlers, energies
// and the energy balance, the unbalanced-force ratio, the sliding fraction and the inertial
// number (DESIGN.md §3). They read the forces of the last evaluation and the current velocities.
#pragma once
#include <graintrace/contact/kinematics.hpp>
#include <graintrace/dem/system.hpp>

#include <cstdint>
#include <vector>

namespace graintrace::dem {

struct DiagnosticsOptions {
  /// A body with fewer contacts among non-rattlers is a rattler (removed iteratively). With
  /// friction two collinear contacts can balance a grain, so 2 (frictionless spheres need 4).
  int rattler_min_contacts = 2;
};

struct Diagnostics {
  std::int64_t step = 0;                    ///< steps taken
  double time = 0.0;                        ///< s
  Mat3 stress = Mat3::Zero();               ///< total stress, compression-positive, Pa
  Mat3 contact_stress = Mat3::Zero();       ///< (1/V) sum_c l (x) f, Pa
  Mat3 kinetic_stress = Mat3::Zero();       ///< (1/V) sum_b m v' (x) v', Pa
  double pressure = 0.0;                    ///< p = tr(sigma)/3, Pa
  double deviator_stress = 0.0;             ///< q = sigma11 - (sigma22 + sigma33)/2, Pa
  double volume = 0.0;                      ///< cell volume, m^3
  double solid_volume = 0.0;                ///< sum of particle volumes, m^3
  double solid_fraction = 0.0;              ///< solid volume / cell volume, 1
  double void_ratio = 0.0;                  ///< (V - V_s) / V_s, 1
  std::int64_t contact_count = 0;           ///< touching pairs
  std::int64_t sliding_count = 0;           ///< touching pairs at the Coulomb limit
  std::int64_t rattler_count = 0;           ///< bodies that are rattlers
  double coordination = 0.0;                ///< 2 C / N, 1
  double coordination_no_rattlers = 0.0;    ///< 2 C' / N' over non-rattlers, 1
  double sliding_fraction = 0.0;            ///< sliding / touching contacts, 1
  double translational_kinetic_energy = 0.0;///< sum m v'^2 / 2, J
  double rotational_kinetic_energy = 0.0;   ///< sum I w^2 / 2, J
  double normal_elastic_energy = 0.0;       ///< J
  double tangential_elastic_energy = 0.0;   ///< J
  double boundary_work = 0.0;               ///< cumulative, J
  double friction_work = 0.0;               ///< cumulative, J
  double damping_work = 0.0;                ///< cumulative viscous + local + body damping, J
  double rescale_work = 0.0;                ///< cumulative energy the model's history update removed (hertz_mindlin), J
  double energy_balance_error = 0.0;        ///< E0 + W_boundary - (kinetic + elastic + friction + damping + rescale), J
  double relative_energy_error = 0.0;       ///< energy_balance_error / max(E0 + |W_boundary|, elastic), 1
  double mean_unbalanced_force = 0.0;       ///< mean |net force| over non-rattlers, N
  double mean_contact_force = 0.0;          ///< mean |f| over touching contacts, N
  double unbalanced_force_ratio = 0.0;      ///< mean_unbalanced_force / mean_contact_force, 1
  double median_diameter = 0.0;             ///< D50 by mass (mass_median_diameter), m
  double inertial_number = 0.0;             ///< I of inertial_number() with the cell's |L11 - L33|, 1
  double kinetic_to_elastic = 0.0;          ///< kinetic / elastic energy, 1
};

/// The paper's D50: the mass-median diameter (soil mechanics grades by mass), m.
[[nodiscard]] double mass_median_diameter(const Particles& particles);
/// The paper's inertial number I = gamma_dot sqrt(m / (p d)) (DESIGN.md §3), defined once for the
/// target, the series and the report: d = D50 by mass, m the mass of a sphere of diameter d at
/// `density`, gamma_dot the shear rate |eps_dot_11 - eps_dot_33| (1/s), p the mean stress (Pa).
[[nodiscard]] double inertial_number(double shear_rate, double pressure, double d50, double density);

[[nodiscard]] Diagnostics compute_diagnostics(const System& system, const DiagnosticsOptions& options = {});
/// Elastic energy stored in all contacts, by the system's contact model, J.
[[nodiscard]] contact::ElasticEnergy elastic_energy(const System& system);
/// Contact stress (1/V) sum_c l (x) f from the stored forces, Pa.
[[nodiscard]] Mat3 contact_stress(const System& system);
/// Kinetic stress (1/V) sum_b m v' (x) v', Pa.
[[nodiscard]] Mat3 kinetic_stress(const System& system);
/// Rattler flags by row: bodies with fewer than min_contacts contacts, removed iteratively.
[[nodiscard]] std::vector<std::uint8_t> find_rattlers(const System& system, int min_contacts = 2);

}  // namespace graintrace::dem
