// The `linear` contact model: linear normal spring f_n = k_n delta and an incremental linear
// tangential spring k_t with Coulomb slip at mu f_n (Cundall & Strack 1979). The cheapest row
// of the registry, used for checks and for quick scenes.
#pragma once
#include <graintrace/contact/incremental_tangential.hpp>
#include <graintrace/contact/material.hpp>

#include <numbers>
#include <string_view>

namespace graintrace::contact {

struct LinearModel {
  static constexpr std::string_view name = "linear";
  static constexpr std::string_view description =
      "linear normal spring k_n delta, incremental linear tangential spring k_t, Coulomb slip at mu f_n";
  static constexpr std::string_view state =
      "tangential_force[3] (N), normal[3] (previous normal), overlap (m, previous)";

  /// Per-run constants.
  struct Constants {
    double normal_stiffness;          ///< k_n, N/m
    double tangential_stiffness;      ///< k_t, N/m
    double friction;                  ///< mu, 1
    double normal_damping_ratio;      ///< fraction of critical, 1
    double tangential_damping_ratio;  ///< fraction of critical, 1
  };

  [[nodiscard]] static Constants prepare(const ContactParams& p) {
    return {p.linear_normal_stiffness, p.linear_tangential_stiffness, p.friction, p.normal_damping_ratio,
            p.tangential_damping_ratio};
  }

  /// Force of a touching pair (k.overlap > 0); updates `history`.
  [[nodiscard]] static ContactOutput evaluate(const Constants& c, const ContactKinematics& k, ContactHistory& history) {
    detail::carry_history(k, history);
    ContactOutput out;
    const double fn = c.normal_stiffness * k.overlap;
    detail::tangential_step(k, history, fn, c.normal_stiffness, c.tangential_stiffness, c.friction,
                            c.normal_damping_ratio, c.tangential_damping_ratio, out);
    history.normal = k.normal;
    history.overlap = k.overlap;
    return out;
  }

  /// No-slip tangential stiffness, N/m.
  [[nodiscard]] static double tangential_stiffness(const Constants& c, double /*overlap*/, double /*effective_radius*/) {
    return c.tangential_stiffness;
  }

  /// Elastic energy: k_n delta^2 / 2 + |f_t|^2 / (2 k_t), J.
  [[nodiscard]] static ElasticEnergy elastic_energy(const Constants& c, const ContactHistory& h, double /*effective_radius*/) {
    if (h.overlap <= 0.0) return {};
    return {0.5 * c.normal_stiffness * h.overlap * h.overlap,
            0.5 * h.tangential_force.squaredNorm() / c.tangential_stiffness};
  }

  /// Stable limit of the pair oscillator, 2 sqrt(m*/k_n) with m* = m_min/2, s.
  [[nodiscard]] static double critical_time_step(const Constants& c, const ContactParams& /*p*/, double /*min_radius*/,
                                                 double min_mass, double /*max_overlap*/) {
    return 2.0 * std::sqrt(0.5 * min_mass / c.normal_stiffness);
  }
};

}  // namespace graintrace::contact
