// Damping terms, rows of the same kind as the models (parameters declared once here) and
// composed with any model by the kernel. Both are given as fractions of critical, as Kuhn's
// DEMPLA documents them ("typically 0.02-0.10"):
// - `viscous` contact damping: f_n -= c_n v_n and f_t -= c_t v_t with c = 2 beta sqrt(m* k),
//   k the model's tangent normal / no-slip tangential stiffness; optionally only while the
//   contact is not sliding (Kuhn's rule), and never tensile in total. Its work is booked.
// - `body` damping of each body's velocity fluctuation about the affine field, translation
//   only (damping spin would suppress the rolling the paper measures): F -= c_b v' with
//   c_b = 2 beta_b sqrt(m_b K_b), K_b the sum of k_n over the body's contacts. Applied by the
//   kernel's integrator, which books its work.
#pragma once
#include <graintrace/contact/kinematics.hpp>
#include <graintrace/contact/law.hpp>

#include <array>
#include <tuple>
#include <string_view>

namespace graintrace::contact {

struct ViscousDamping {
  static constexpr std::string_view name = "viscous";
  static constexpr std::array<LawParam, 3> parameters = {
      LawParam{"normal_damping_ratio", "1", 0.0, 0.0, 1.0, false,
               "viscous normal contact damping, fraction of critical 2 sqrt(m* k_n) (0: off)"},
      LawParam{"tangential_damping_ratio", "1", 0.0, 0.0, 1.0, false,
               "viscous tangential contact damping, fraction of critical 2 sqrt(m* k_t) (0: off)"},
      LawParam{"damping_only_sticking", "1", 1.0, 0.0, 1.0, false,
               "viscous contact damping acts only while the contact is not sliding (Kuhn); false: the normal part always",
               LawParamKind::boolean}};

  struct Constants {
    double normal_ratio;      ///< beta_n, 1
    double tangential_ratio;  ///< beta_t, 1
    bool only_sticking;       ///< no viscous force while sliding
    [[nodiscard]] bool active() const { return normal_ratio > 0.0 || tangential_ratio > 0.0; }
  };
  [[nodiscard]] static Constants prepare(const ContactLaw& law) {
    return {law.value("normal_damping_ratio"), law.value("tangential_damping_ratio"),
            law.value("damping_only_sticking") != 0.0};
  }

  /// Adds the viscous force to out.force; returns the work it dissipates in this step, J. Both
  /// terms are evaluated, a ratio of 0 giving the model's force unchanged; the kernel's lean
  /// path does not call this when neither is active.
  template <class T>
  [[nodiscard]] static T apply(const Constants& c, const PairKinematics<T>& k, ModelOutput<T>& out) {
    using namespace simd;
    T work = splat<T>(0.0);
    const V3<T>& n = k.normal;
    const T vn = dot(k.relative_velocity, n);
    const V3<T> vt = axpy(k.relative_velocity, -vn, n);
    const auto on = c.only_sticking ? !out.sliding : (out.sliding == out.sliding);
    T fn_total = out.normal_force;
    {
      const T cn = 2.0 * c.normal_ratio * sqrt(k.effective_mass * out.normal_stiffness);
      const T damped = out.normal_force - cn * vn;
      fn_total = select(on, select(damped > 0.0, damped, splat<T>(0.0)), out.normal_force);  // never tensile
      work = -(fn_total - out.normal_force) * vn * k.time_step;
    }
    V3<T> ft_total = out.tangential_force;
    {
      const T ct = select(land(on, !out.sliding), 2.0 * c.tangential_ratio * sqrt(k.effective_mass * out.tangential_stiffness),
                          splat<T>(0.0));
      ft_total = axpy(ft_total, -ct, vt);
      work = work + ct * norm2(vt) * k.time_step;
    }
    out.force = axpy(ft_total, fn_total, n);
    return work;
  }
};

struct BodyDamping {
  static constexpr std::string_view name = "body";
  static constexpr std::array<LawParam, 1> parameters = {
      LawParam{"body_damping_ratio", "1", 0.0, 0.0, 1.0, false,
               "damping of each body's velocity fluctuation (translation only), fraction of critical "
               "2 sqrt(m K), K the sum of its contacts' k_n (0: off)"}};
};

/// The damping terms, composed with every model.
using DampingTable = std::tuple<ViscousDamping, BodyDamping>;

}  // namespace graintrace::contact
