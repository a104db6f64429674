// The tangential law shared by the incremental models (linear and Hertz-Mindlin), over a number
// type: carry the stored force with the contact plane (zero on first touch), add -k_t times
// the tangential displacement increment, cap at mu f_n (Coulomb) and book what the cap removes
// from the spring. The spring stores |f_t|^2 / (2 k_t); a return to the cap from the trial
// force f* removes (|f*|^2 - (mu f_n)^2) / (2 k_t), which is the work the ledger books as
// friction (so the elastic energy, the work of the contact force and the friction close).
#pragma once
#include <graintrace/contact/kinematics.hpp>

namespace graintrace::contact::detail {

/// The stored tangential force carried into the current contact plane; zero on first touch.
template <class T>
[[nodiscard]] inline V3<T> carry_stored_force(const PairKinematics<T>& k, const V3<T>& stored) {
  using namespace simd;
  const V3<T> t = carry_with_contact_plane(stored, k.previous_normal, k.normal, k.twirl_angle);
  return select<T>(k.previous_overlap <= 0.0, zero3<T>(), t);
}

/// One Coulomb step of an incremental tangential spring from the carried force `carried`;
/// fills out (force, tangential force, stiffnesses, friction work, sliding) and the new
/// stored force. `inverse_kt` is 1 / k_t.
template <class T>
inline void coulomb_step(const PairKinematics<T>& k, const V3<T>& carried, T fn, T kn, T kt, T inverse_kt,
                         double friction, V3<T>& stored, ModelOutput<T>& out) {
  using namespace simd;
  const V3<T>& n = k.normal;
  const T vn = dot(k.relative_velocity, n);
  const V3<T> vt = axpy(k.relative_velocity, -vn, n);
  // Elastic trial force: the force on second opposes second's slip relative to first.
  V3<T> ft = axpy(carried, -(kt * k.time_step), vt);
  const T cap = friction * fn;
  const T ft2 = norm2(ft);
  out.sliding = ft2 > cap * cap;
  out.friction_work = splat<T>(0.0);
  if (any(out.sliding)) {  // rare in a quasi-static run: the square root only then
    const T ft_norm = sqrt(ft2);
    ft = scale(select(out.sliding, cap / ft_norm, splat<T>(1.0)), ft);
    const T work_in = -0.5 * dot(add(carried, ft), vt) * k.time_step;
    const T stored_change = 0.5 * (norm2(ft) - norm2(carried)) * inverse_kt;
    out.friction_work = select(out.sliding, work_in - stored_change, splat<T>(0.0));
  }
  stored = ft;
  out.tangential_force = ft;
  out.force = axpy(ft, fn, n);
  out.normal_force = fn;
  out.normal_stiffness = kn;
  out.tangential_stiffness = kt;
}

}  // namespace graintrace::contact::detail
