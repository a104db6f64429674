// The `hertz_mindlin` contact model: Hertz normal force f_n = (4/3) E* sqrt(R*) delta^(3/2)
// (Johnson 1985, eq. 4.23) with an incremental Mindlin tangential spring of no-slip stiffness
// k_t = 8 G* a, a = sqrt(R* delta) (Mindlin 1949), Coulomb cap mu f_n with sliding. When the
// contact unloads (delta decreasing) the stored tangential force is scaled by a_new/a_old so
// that unloading at fixed tangential position never raises the ratio |f_t| / k_t (Thornton et
// al. 2011). This is the incremental approximation; the full Cattaneo-Mindlin history (Jäger
// algorithm, the paper's model) will be a separate registry row.
#pragma once
#include <graintrace/contact/incremental_tangential.hpp>
#include <graintrace/contact/material.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

namespace graintrace::contact {

struct HertzMindlinModel {
  static constexpr std::string_view name = "hertz_mindlin";
  static constexpr std::string_view description =
      "Hertz normal (4/3) E* sqrt(R*) delta^1.5, incremental Mindlin tangential k_t = 8 G* a, Coulomb slip at mu f_n";
  static constexpr std::string_view state =
      "tangential_force[3] (N), normal[3] (previous normal), overlap (m, previous)";

  /// Per-run constants.
  struct Constants {
    double effective_young;           ///< E*, Pa
    double effective_shear;           ///< G*, Pa
    double friction;                  ///< mu, 1
    double normal_damping_ratio;      ///< fraction of critical, 1
    double tangential_damping_ratio;  ///< fraction of critical, 1
  };

  [[nodiscard]] static Constants prepare(const ContactParams& p) {
    return {effective_young_modulus(p.material, p.material), effective_shear_modulus(p.material, p.material),
            p.friction, p.normal_damping_ratio, p.tangential_damping_ratio};
  }

  /// Hertz normal force at overlap delta (m) for effective radius R* (m), N.
  [[nodiscard]] static double normal_force(const Constants& c, double overlap, double effective_radius) {
    const double a = std::sqrt(effective_radius * overlap);
    return 4.0 / 3.0 * c.effective_young * a * overlap;
  }

  /// Force of a touching pair (k.overlap > 0); updates `history`.
  [[nodiscard]] static ContactOutput evaluate(const Constants& c, const ContactKinematics& k, ContactHistory& history) {
    detail::carry_history(k, history);
    if (history.overlap > 0.0 && k.overlap < history.overlap) {
      history.tangential_force = geom::scale3(std::sqrt(k.overlap / history.overlap), history.tangential_force);  // a_new / a_old
    }
    const double a = std::sqrt(k.effective_radius * k.overlap);   // contact radius, m
    const double fn = 4.0 / 3.0 * c.effective_young * a * k.overlap;
    const double kn = 2.0 * c.effective_young * a;                  // d f_n / d delta, N/m
    const double kt = 8.0 * c.effective_shear * a;                  // Mindlin no-slip stiffness, N/m
    ContactOutput out;
    detail::tangential_step(k, history, fn, kn, kt, c.friction, c.normal_damping_ratio,
                            c.tangential_damping_ratio, out);
    history.normal = k.normal;
    history.overlap = k.overlap;
    return out;
  }

  /// No-slip tangential stiffness 8 G* sqrt(R* delta), N/m.
  [[nodiscard]] static double tangential_stiffness(const Constants& c, double overlap, double effective_radius) {
    return 8.0 * c.effective_shear * std::sqrt(effective_radius * std::max(overlap, 0.0));
  }

  /// Elastic energy: (8/15) E* sqrt(R*) delta^(5/2) + |f_t|^2 / (2 k_t), J.
  [[nodiscard]] static ElasticEnergy elastic_energy(const Constants& c, const ContactHistory& h, double effective_radius) {
    if (h.overlap <= 0.0) return {};
    const double a = std::sqrt(effective_radius * h.overlap);
    const double kt = 8.0 * c.effective_shear * a;
    return {8.0 / 15.0 * c.effective_young * a * h.overlap * h.overlap, 0.5 * h.tangential_force.squaredNorm() / kt};
  }

  /// Stable limit: the smaller of the Rayleigh time pi r sqrt(rho/G) / (0.1631 nu + 0.8766)
  /// of the smallest particle and, when contacts exist, 2 sqrt(m*/k_n) at the largest overlap, s.
  [[nodiscard]] static double critical_time_step(const Constants& c, const ContactParams& p, double min_radius,
                                                 double min_mass, double max_overlap) {
    const Material& m = p.material;
    double dt = std::numbers::pi * min_radius * std::sqrt(m.density / m.shear_modulus) /
                (0.1631 * m.poisson_ratio + 0.8766);
    if (max_overlap > 0.0) {
      const double kn = 2.0 * c.effective_young * std::sqrt(0.5 * min_radius * max_overlap);
      dt = std::min(dt, 2.0 * std::sqrt(0.5 * min_mass / kn));
    }
    return dt;
  }
};

}  // namespace graintrace::contact
