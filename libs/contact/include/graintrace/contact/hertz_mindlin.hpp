// The `hertz_mindlin` contact model: Hertz normal force f_n = (4/3) E* sqrt(R*) delta^(3/2)
// (Johnson 1985, eq. 4.23) with an incremental Mindlin tangential spring of no-slip stiffness
// k_t = 8 G* a, a = sqrt(R* delta) (Mindlin 1949), Coulomb cap mu f_n with sliding. When the
// contact unloads (delta decreasing) the stored tangential force is scaled by a_new/a_old so
// that unloading at fixed tangential position never raises |f_t| / k_t (Thornton et al. 2011).
// The spring stores |f_t|^2 / (2 k_t); a change of k_t with the contact radius (f_t kept on
// loading, scaled on unloading) removes energy from it, booked as rescale_work. This is the
// incremental approximation; `jager` is the full Cattaneo-Mindlin history.
#pragma once
#include <graintrace/contact/incremental_tangential.hpp>
#include <graintrace/contact/law.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string_view>

namespace graintrace::contact {

/// Parameters every elastic (Hertzian) model of the table declares.
inline constexpr LawParam k_shear_modulus{"shear_modulus", "Pa", 29.0e9, 0.0, 1.0e13, true,
                                          "grain shear modulus G (paper: 29 GPa)"};
inline constexpr LawParam k_poisson_ratio{"poisson_ratio", "1", 0.15, -1.0, 0.5, true,
                                          "grain Poisson ratio (paper: 0.15)", LawParamKind::real, true};
inline constexpr LawParam k_friction{"friction", "1", 0.60, 0.0, 10.0, false,
                                     "inter-particle friction coefficient mu (paper: 0.6)"};

/// Rayleigh time pi r sqrt(rho/G) / (0.1631 nu + 0.8766) of a sphere of radius r, s.
[[nodiscard]] inline double rayleigh_time(double radius, double density, double shear_modulus, double poisson_ratio) {
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}

/// Mindlin's no-slip tangential stiffness 8 G* sqrt(R* delta), N/m.
[[nodiscard]] inline double mindlin_stiffness(double effective_shear, double overlap, double effective_radius) {
  return 8.0 * effective_shear * std::sqrt(effective_radius * std::max(overlap, 0.0));
}

/// Stable limit of a Hertzian scene: the smaller of the Rayleigh time of the smallest particle
/// and, when contacts exist, 2 sqrt(m*/k_n) at the largest overlap, s.
[[nodiscard]] inline double hertz_critical_time_step(double effective_young, double shear_modulus, double poisson_ratio,
                                                     double min_radius, double min_mass, double density,
                                                     double max_overlap) {
  double dt = rayleigh_time(min_radius, density, shear_modulus, poisson_ratio);
  if (max_overlap > 0.0) {
    const double kn = 2.0 * effective_young * std::sqrt(0.5 * min_radius * max_overlap);
    dt = std::min(dt, 2.0 * std::sqrt(0.5 * min_mass / kn));
  }
  return dt;
}

struct HertzMindlinModel {
  static constexpr std::string_view name = "hertz_mindlin";
  static constexpr std::string_view description =
      "Hertz normal (4/3) E* sqrt(R*) delta^1.5, incremental Mindlin tangential k_t = 8 G* a, Coulomb slip at mu f_n";
  static constexpr std::array<LawParam, 3> parameters = {k_shear_modulus, k_poisson_ratio, k_friction};
  static constexpr std::array<HistoryField, 1> history_fields = {
      HistoryField{"tangential_force", "N", 3, true, "stored elastic tangential force on the second body"}};
  /// The per-contact history, over a number type (field order as history_fields).
  template <class T>
  struct History {
    V3<T> tangential_force;
  };
  static constexpr int max_lanes = 8;  ///< evaluate runs in any pack width

  /// Per-run constants.
  struct Constants {
    double effective_young;  ///< E*, Pa
    double effective_shear;  ///< G*, Pa
    double friction;         ///< mu, 1
    double shear_modulus;    ///< G, Pa
    double poisson_ratio;    ///< nu, 1
  };

  [[nodiscard]] static Constants prepare(const ContactLaw& law) {
    const double g = law.value("shear_modulus");
    const double nu = law.value("poisson_ratio");
    return {effective_young_modulus(g, nu), effective_shear_modulus(g, nu), law.value("friction"), g, nu};
  }

  /// Hertz normal force at overlap delta (m) for effective radius R* (m), N.
  [[nodiscard]] static double normal_force(const Constants& c, double overlap, double effective_radius) {
    const double a = std::sqrt(effective_radius * overlap);
    return 4.0 / 3.0 * c.effective_young * a * overlap;
  }

  /// Hertz normal force and stiffness and Mindlin's no-slip k_t, with a = sqrt(R* delta) the
  /// contact radius (Johnson 1985, eqs. 4.22-4.23; Mindlin 1949).
  template <class T>
  [[nodiscard]] static NormalLaw<T> normal(const Constants& c, const PairKinematics<T>& k) {
    using namespace simd;
    const T a = sqrt(k.effective_radius * k.overlap);
    return {4.0 / 3.0 * c.effective_young * a * k.overlap, 2.0 * c.effective_young * a, 8.0 * c.effective_shear * a};
  }

  /// Forces of touching pairs (k.overlap > 0); updates `history`.
  template <class T>
  [[nodiscard]] static ModelOutput<T> evaluate(const Constants& c, const PairKinematics<T>& k, History<T>& history) {
    using namespace simd;
    const V3<T> carried = detail::carry_stored_force(k, history.tangential_force);
    const NormalLaw<T> law = normal(c, k);
    const T fn = law.force;
    const T kn = law.stiffness;
    const T kt = law.tangential_stiffness;
    const T inverse_kt = 1.0 / kt;
    // s = a_new / a_old (1 on first touch); computed for every lane: about half the contacts
    // unload in any step, so a branch would be mispredicted more often than the root costs.
    const auto touching_before = k.previous_overlap > 0.0;
    const T s = sqrt(k.overlap / select(touching_before, k.previous_overlap, k.overlap));
    const auto unloading = land(touching_before, k.overlap < k.previous_overlap);
    const T stored_energy = 0.5 * norm2(carried) * inverse_kt;  // |f_t|^2 / (2 k_t) at the new k_t
    ModelOutput<T> out;
    out.rescale_work = stored_energy * select(unloading, s * (1.0 - s), s - 1.0);
    const V3<T> scaled = scale(select(unloading, s, splat<T>(1.0)), carried);
    detail::coulomb_step(k, scaled, fn, kn, kt, inverse_kt, c.friction, history.tangential_force, out);
    return out;
  }

  /// No-slip tangential stiffness 8 G* sqrt(R* delta), N/m.
  [[nodiscard]] static double tangential_stiffness(const Constants& c, double overlap, double effective_radius) {
    return mindlin_stiffness(c.effective_shear, overlap, effective_radius);
  }
  /// Stored elastic tangential force on second, N.
  [[nodiscard]] static Vec3 tangential_force(const History<double>& h) { return to_vec3(h.tangential_force); }

  /// Elastic energy: (8/15) E* sqrt(R*) delta^(5/2) + |f_t|^2 / (2 k_t), J.
  [[nodiscard]] static ElasticEnergy elastic_energy(const Constants& c, const History<double>& h, double overlap,
                                                    double effective_radius) {
    if (overlap <= 0.0) return {};
    const double a = std::sqrt(effective_radius * overlap);
    const double kt = 8.0 * c.effective_shear * a;
    return {8.0 / 15.0 * c.effective_young * a * overlap * overlap, 0.5 * simd::norm2(h.tangential_force) / kt};
  }

  /// Stable limit (hertz_critical_time_step), s.
  [[nodiscard]] static double critical_time_step(const Constants& c, double min_radius, double min_mass, double density,
                                                 double max_overlap) {
    return hertz_critical_time_step(c.effective_young, c.shear_modulus, c.poisson_ratio, min_radius, min_mass, density,
                                    max_overlap);
  }
};

}  // namespace graintrace::contact
