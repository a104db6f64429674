// Two contacts at once: the `hertz_mindlin` force of two touching pairs computed in the two
// lanes of a 128-bit vector of doubles (SSE2, the x86-64 baseline; GCC/Clang vector extensions).
// Every lane performs exactly the operations of make_pair_kinematics + HertzMindlinModel::evaluate
// (no damping) in the same order, and SSE2 has no fused multiply-add, so each lane's result has
// the same bits as the scalar routine (tests/contact/test_hertz_mindlin_x2.cpp). Branches of the
// scalar code (first touch, unloading, Coulomb slip, the series / division switches of the
// objectivity rotation) become lane selects. The kernel uses it when the model is hertz_mindlin
// and both viscous damping ratios are 0; anything else takes the scalar path.
#pragma once
#include <graintrace/contact/hertz_mindlin.hpp>

#if defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
#define GRAINTRACE_HAVE_X2 1
#include <emmintrin.h>

namespace graintrace::contact::x2 {

using v2d = double __attribute__((vector_size(16)));    ///< two doubles
using v2l = decltype(v2d{} < v2d{});                    ///< two lane masks (all ones / all zeros)

[[nodiscard]] inline v2d splat(double a) { return v2d{a, a}; }
[[nodiscard]] inline v2d select(v2l mask, v2d yes, v2d no) {
  return reinterpret_cast<v2d>((mask & reinterpret_cast<v2l>(yes)) | (~mask & reinterpret_cast<v2l>(no)));
}
[[nodiscard]] inline v2d sqrt2(v2d a) { return reinterpret_cast<v2d>(_mm_sqrt_pd(reinterpret_cast<__m128d>(a))); }
/// True when some lane of the mask is set.
[[nodiscard]] inline bool any(v2l mask) { return _mm_movemask_pd(reinterpret_cast<__m128d>(mask)) != 0; }
/// True when every lane of the mask is set.
[[nodiscard]] inline bool all(v2l mask) { return _mm_movemask_pd(reinterpret_cast<__m128d>(mask)) == 3; }

/// A pair of 3-vectors, one per lane.
struct V3 {
  v2d x, y, z;
};
[[nodiscard]] inline V3 load(const Vec3& a, const Vec3& b) {
  return {v2d{a.x(), b.x()}, v2d{a.y(), b.y()}, v2d{a.z(), b.z()}};
}
[[nodiscard]] inline Vec3 lane(const V3& a, int k) { return {a.x[k], a.y[k], a.z[k]}; }
/// Write lane k of a into out, component by component.
inline void store(Vec3& out, const V3& a, int k) {
  double* o = out.data();
  o[0] = a.x[k];
  o[1] = a.y[k];
  o[2] = a.z[k];
}
// The same association as geom::dot3, cross3, scale3, add3, sub3, axpy3.
[[nodiscard]] inline v2d dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
[[nodiscard]] inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[nodiscard]] inline V3 scale(v2d s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
[[nodiscard]] inline V3 add(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
[[nodiscard]] inline V3 sub(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
[[nodiscard]] inline V3 axpy(const V3& a, v2d s, const V3& b) { return {a.x + s * b.x, a.y + s * b.y, a.z + s * b.z}; }
[[nodiscard]] inline V3 select(v2l mask, const V3& yes, const V3& no) {
  return {select(mask, yes.x, no.x), select(mask, yes.y, no.y), select(mask, yes.z, no.z)};
}

/// What the scalar path passes to make_pair_kinematics and finds in the history, per lane.
struct PairInput {
  V3 branch;              ///< l, m
  v2d distance;           ///< |l|, m
  V3 centre_velocity;     ///< v2 - v1 (+ L l), m/s
  V3 omega_first;         ///< rad/s
  V3 omega_second;        ///< rad/s
  v2d radius_first;       ///< m
  v2d radius_second;      ///< m
  v2d effective_radius;   ///< R*, m
  V3 tangential_force;    ///< history: stored f_t, N
  V3 previous_normal;     ///< history: n at the last evaluation
  v2d previous_overlap;   ///< history: delta at the last evaluation, m
};

/// The scalar path's kinematics, ContactOutput and updated history, per lane.
struct PairResult {
  V3 normal;              ///< n (also the new history normal)
  v2d overlap;            ///< delta, m (also the new history overlap)
  V3 tangential_force;    ///< new history f_t, N
  V3 force;               ///< force of first on second, N
  v2d normal_force;       ///< elastic f_n, N
  v2d normal_stiffness;   ///< k_n, N/m
  v2d friction_work;      ///< J
  v2l sliding;            ///< lane mask: at the Coulomb limit
};

/// make_pair_kinematics + HertzMindlinModel::evaluate for two touching pairs, no viscous damping.
[[nodiscard, gnu::always_inline]] inline PairResult hertz_mindlin(const HertzMindlinModel::Constants& c, const PairInput& in, double dt) {
  PairResult r;
  // make_pair_kinematics
  const V3 n = scale(1.0 / in.distance, in.branch);
  const v2d overlap = in.radius_first + in.radius_second - in.distance;
  const v2d arm_first = in.radius_first - 0.5 * overlap;
  const v2d arm_second = in.radius_second - 0.5 * overlap;
  const V3 arm_spin = add(scale(arm_first, in.omega_first), scale(arm_second, in.omega_second));
  const V3 relative_velocity = sub(in.centre_velocity, cross(arm_spin, n));
  const v2d twirl = 0.5 * dot(add(in.omega_first, in.omega_second), n) * dt;

  // carry_history: zero on first touch, else carry_with_contact_plane
  V3 t = in.tangential_force;
  {
    const V3& n0 = in.previous_normal;
    // The divisions are only evaluated when some lane needs them (rare in quasi-static runs).
    const v2d e = 1.0 - dot(n0, n);
    const v2l small_turn = e < 1e-8;
    v2d inv_one_plus_c = 0.5 * (1.0 + 0.5 * e);
    if (!all(small_turn)) inv_one_plus_c = select(small_turn, inv_one_plus_c, 1.0 / (2.0 - e));
    t = axpy(t, -(dot(t, n) * inv_one_plus_c), add(n0, n));
    const v2d h = 0.5 * twirl;
    const v2d h2 = h * h;
    const v2l small_twirl = h2 < 1e-8;
    v2d inv = 1.0 - h2;
    if (!all(small_twirl)) inv = select(small_twirl, inv, 1.0 / (1.0 + h2));
    const v2d cos_t = (1.0 - h2) * inv;
    const v2d sin_t = 2.0 * h * inv;
    t = add(scale(cos_t, t), scale(sin_t, cross(n, t)));
  }
  const v2l fresh = in.previous_overlap <= 0.0;
  t = select(fresh, V3{splat(0.0), splat(0.0), splat(0.0)}, t);
  // unloading: f_t *= a_new / a_old
  const v2l unloading = (in.previous_overlap > 0.0) & (overlap < in.previous_overlap);
  // Computed for both lanes every time: about half the contacts unload in any step, so a
  // branch on it would be mispredicted more often than the square root costs.
  t = scale(select(unloading, sqrt2(overlap / in.previous_overlap), splat(1.0)), t);

  const v2d a = sqrt2(in.effective_radius * overlap);
  const v2d fn = 4.0 / 3.0 * c.effective_young * a * overlap;
  const v2d kn = 2.0 * c.effective_young * a;
  const v2d kt = 8.0 * c.effective_shear * a;

  // tangential_step without damping
  const v2d vn = dot(relative_velocity, n);
  const V3 vt = axpy(relative_velocity, -vn, n);
  V3 ft = axpy(t, -(kt * dt), vt);
  const v2d cap = c.friction * fn;
  const v2d ft2 = ft.x * ft.x + ft.y * ft.y + ft.z * ft.z;
  const v2l sliding = ft2 > cap * cap;
  r.friction_work = splat(0.0);
  if (any(sliding)) {
    const v2d ft_norm = sqrt2(ft2);
    r.friction_work = select(sliding, cap * (ft_norm - cap) / kt, splat(0.0));
    ft = scale(select(sliding, cap / ft_norm, splat(1.0)), ft);
  }

  r.normal = n;
  r.overlap = overlap;
  r.tangential_force = ft;
  r.force = axpy(ft, fn, n);
  r.normal_force = fn;
  r.normal_stiffness = kn;
  r.sliding = sliding;
  return r;
}

}  // namespace graintrace::contact::x2
#endif
