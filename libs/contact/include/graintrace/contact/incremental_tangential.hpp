// The tangential law shared by the incremental models (linear and Hertz-Mindlin): carry the
// stored force with the contact plane, add k_t times the tangential displacement increment,
// cap at mu f_n (Coulomb) and book the work dissipated by sliding; optional viscous damping.
#pragma once
#include <graintrace/contact/kinematics.hpp>

#include <algorithm>
#include <cmath>

namespace graintrace::contact::detail {

/// Damping coefficient 2 beta sqrt(m* k), N s/m.
[[nodiscard]] inline double viscous_coefficient(double ratio, double effective_mass, double stiffness) {
  return ratio > 0.0 ? 2.0 * ratio * std::sqrt(effective_mass * stiffness) : 0.0;
}

/// One step of an incremental tangential spring with Coulomb slip and viscous damping.
/// `history.tangential_force` must already be carried into the current plane. Fills
/// out.force (normal and tangential), out.sliding and the dissipated work.
inline void tangential_step(const ContactKinematics& k, ContactHistory& history, double normal_force,
                            double normal_stiffness, double tangential_stiffness, double friction,
                            double normal_damping_ratio, double tangential_damping_ratio, ContactOutput& out) {
  using namespace geom;
  const Vec3& n = k.normal;
  const double vn = dot3(k.relative_velocity, n);
  const Vec3 vt = axpy3(k.relative_velocity, -vn, n);

  // Elastic tangential trial force: the force on second opposes second's slip relative to first.
  Vec3 ft = axpy3(history.tangential_force, -(tangential_stiffness * k.time_step), vt);
  const double cap = friction * normal_force;
  const double ft2 = norm2(ft);
  out.sliding = false;
  out.friction_work = 0.0;
  if (ft2 > cap * cap) {
    const double ft_norm = std::sqrt(ft2);
    const double scale = cap / ft_norm;
    out.friction_work = cap * (ft_norm - cap) / tangential_stiffness;  // mu f_n times the slip distance
    ft = scale3(scale, ft);
    out.sliding = true;
  }
  history.tangential_force = ft;

  // Viscous damping (off by default); the total normal force is never tensile.
  double fn_total = normal_force;
  Vec3 ft_total = ft;
  out.damping_work = 0.0;
  if (normal_damping_ratio > 0.0) {
    const double cn = viscous_coefficient(normal_damping_ratio, k.effective_mass, normal_stiffness);
    fn_total = std::max(0.0, normal_force - cn * vn);
    out.damping_work -= (fn_total - normal_force) * vn * k.time_step;
  }
  if (tangential_damping_ratio > 0.0 && !out.sliding) {
    const double ct = viscous_coefficient(tangential_damping_ratio, k.effective_mass, tangential_stiffness);
    ft_total = axpy3(ft_total, -ct, vt);
    out.damping_work += ct * norm2(vt) * k.time_step;
  }
  out.normal_force = normal_force;
  out.normal_stiffness = normal_stiffness;
  out.force = axpy3(ft_total, fn_total, n);
}

/// Start or continue a contact: zero state on first touch, else carry it with the plane.
inline void carry_history(const ContactKinematics& k, ContactHistory& history) {
  if (history.overlap <= 0.0) {
    history.tangential_force.setZero();
  } else {
    carry_with_contact_plane(history.tangential_force, history.normal, k.normal, k.twirl_angle);
  }
}

}  // namespace graintrace::contact::detail
