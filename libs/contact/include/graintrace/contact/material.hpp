// Elastic-frictional material constants of the grains and the contact parameters every model
// reads, with the paper's defaults (quartz: G = 29 GPa, nu = 0.15, mu = 0.60, rho = 2650
// kg/m^3), and the effective moduli E* and G* of a pair (Johnson 1985, §4.2 and §7.2).
#pragma once
#include <graintrace/geom/shape.hpp>

namespace graintrace::contact {

/// Elastic constants and density of the grain material.
struct Material {
  double shear_modulus = 29.0e9;            ///< G, Pa
  double poisson_ratio = 0.15;              ///< nu, 1
  double density = geom::k_quartz_density;  ///< rho, kg/m^3
  /// Young's modulus E = 2 G (1 + nu), Pa.
  [[nodiscard]] double young_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson_ratio); }
};

/// E* = [ (1 - nu1^2)/E1 + (1 - nu2^2)/E2 ]^-1, Pa (Johnson 1985, eq. 4.22).
[[nodiscard]] double effective_young_modulus(const Material& a, const Material& b);
/// G* = [ (2 - nu1)/G1 + (2 - nu2)/G2 ]^-1, Pa, so that Mindlin's no-slip stiffness is 8 G* a.
[[nodiscard]] double effective_shear_modulus(const Material& a, const Material& b);

/// Everything a contact model may read; each model uses the fields it needs.
struct ContactParams {
  Material material;                          ///< grain material (identical spheres)
  double friction = 0.60;                     ///< mu, Coulomb friction coefficient, 1
  double normal_damping_ratio = 0.0;          ///< viscous normal damping, fraction of critical 2 sqrt(m* k_n), 1
  double tangential_damping_ratio = 0.0;      ///< viscous tangential damping, fraction of critical 2 sqrt(m* k_t), 1
  double linear_normal_stiffness = 1.0e5;     ///< k_n of the linear model, N/m
  double linear_tangential_stiffness = 8.0e4; ///< k_t of the linear model, N/m
};

}  // namespace graintrace::contact
