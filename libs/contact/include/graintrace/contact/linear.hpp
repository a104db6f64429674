// The `linear` contact model: linear normal spring f_n = k_n delta and an incremental linear
// tangential spring k_t with Coulomb slip at mu f_n (Cundall & Strack 1979). The cheapest row
// of the registry, used for checks and for quick scenes.
#pragma once
#include <graintrace/contact/hertz_mindlin.hpp>

#include <array>
#include <cmath>
#include <string_view>

namespace graintrace::contact {

struct LinearModel {
  static constexpr std::string_view name = "linear";
  static constexpr std::string_view description =
      "linear normal spring k_n delta, incremental linear tangential spring k_t, Coulomb slip at mu f_n";
  static constexpr std::array<LawParam, 3> parameters = {
      LawParam{"linear_normal_stiffness", "N m-1", 1.0e5, 0.0, 1.0e15, true, "k_n of the linear model"},
      LawParam{"linear_tangential_stiffness", "N m-1", 8.0e4, 0.0, 1.0e15, true, "k_t of the linear model"},
      k_friction};
  static constexpr std::array<HistoryField, 1> history_fields = HertzMindlinModel::history_fields;
  template <class T>
  using History = HertzMindlinModel::History<T>;
  static constexpr int max_lanes = 8;

  /// Per-run constants.
  struct Constants {
    double normal_stiffness;      ///< k_n, N/m
    double tangential_stiffness;  ///< k_t, N/m
    double friction;              ///< mu, 1
  };

  [[nodiscard]] static Constants prepare(const ContactLaw& law) {
    return {law.value("linear_normal_stiffness"), law.value("linear_tangential_stiffness"), law.value("friction")};
  }

  /// k_n delta, k_n and k_t.
  template <class T>
  [[nodiscard]] static NormalLaw<T> normal(const Constants& c, const PairKinematics<T>& k) {
    using namespace simd;
    return {c.normal_stiffness * k.overlap, splat<T>(c.normal_stiffness), splat<T>(c.tangential_stiffness)};
  }

  /// Forces of touching pairs (k.overlap > 0); updates `history`.
  template <class T>
  [[nodiscard]] static ModelOutput<T> evaluate(const Constants& c, const PairKinematics<T>& k, History<T>& history) {
    using namespace simd;
    const V3<T> carried = detail::carry_stored_force(k, history.tangential_force);
    ModelOutput<T> out;
    out.rescale_work = splat<T>(0.0);
    const NormalLaw<T> law = normal(c, k);
    detail::coulomb_step(k, carried, law.force, law.stiffness, law.tangential_stiffness,
                         splat<T>(1.0 / c.tangential_stiffness), c.friction, history.tangential_force, out);
    return out;
  }

  /// No-slip tangential stiffness, N/m.
  [[nodiscard]] static double tangential_stiffness(const Constants& c, double /*overlap*/, double /*effective_radius*/) {
    return c.tangential_stiffness;
  }
  [[nodiscard]] static Vec3 tangential_force(const History<double>& h) { return to_vec3(h.tangential_force); }

  /// Elastic energy: k_n delta^2 / 2 + |f_t|^2 / (2 k_t), J.
  [[nodiscard]] static ElasticEnergy elastic_energy(const Constants& c, const History<double>& h, double overlap,
                                                    double /*effective_radius*/) {
    if (overlap <= 0.0) return {};
    return {0.5 * c.normal_stiffness * overlap * overlap, 0.5 * simd::norm2(h.tangential_force) / c.tangential_stiffness};
  }

  /// Stable limit of the pair oscillator, 2 sqrt(m*/k_n) with m* = m_min/2, s.
  [[nodiscard]] static double critical_time_step(const Constants& c, double /*min_radius*/, double min_mass,
                                                 double /*density*/, double /*max_overlap*/) {
    return 2.0 * std::sqrt(0.5 * min_mass / c.normal_stiffness);
  }
};

}  // namespace graintrace::contact
