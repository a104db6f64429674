// The geometry and motion of a touching pair as every contact model sees it, over a number
// type T (double, or a pack of doubles: one contact per lane; see core/simd.hpp). The branch
// vector l points from first to second and the unit normal is n = l / |l|. The force a model
// returns is the force that `first` exerts on `second` (DESIGN.md §3), repulsive along +n.
// The relative velocity is that of second's surface relative to first's at the contact point.
// The previous normal and overlap are the kernel's (it keeps them per pair), so a model's own
// history holds only what the model needs beyond the geometry.
#pragma once
#include <graintrace/core/simd.hpp>
#include <graintrace/geom/vector.hpp>

namespace graintrace::contact {

using geom::Vec3;
using simd::V3;

/// Geometry and motion of touching pairs in one step, one per lane.
template <class T>
struct PairKinematics {
  V3<T> normal;              ///< unit normal n, from first to second
  T overlap;                 ///< delta = r1 + r2 - |l|, m (> 0: touching)
  V3<T> relative_velocity;   ///< velocity of second's surface relative to first's at the contact, m/s
  T twirl_angle;             ///< rotation of the contact plane about n in this step: (w1 + w2)/2 . n dt, rad
  T effective_radius;        ///< R* = r1 r2 / (r1 + r2), m
  T effective_mass;          ///< m* = m1 m2 / (m1 + m2), kg
  V3<T> previous_normal;     ///< n at the last evaluation (any unit vector on first touch)
  T previous_overlap;        ///< delta at the last evaluation, m (<= 0: first touch)
  double time_step;          ///< dt over which the tangential increment is taken, s (0: no increment)
};

/// What a model returns for touching pairs, one per lane (elastic part; damping terms add theirs).
template <class T>
struct ModelOutput {
  V3<T> force;               ///< elastic force of first on second, N
  V3<T> tangential_force;    ///< its tangential part (on second), N
  T normal_force;            ///< elastic normal force f_n >= 0, N
  T normal_stiffness;        ///< tangent normal stiffness d f_n / d delta, N/m
  T tangential_stiffness;    ///< no-slip tangential stiffness, N/m
  T friction_work;           ///< dissipated by slip in this step, J
  T rescale_work;            ///< removed from the stored tangential energy by the model's own history update, J
  simd::Mask<T> sliding;     ///< at the Coulomb limit
};

/// A model's normal law at the current overlap: what its evaluate and the frictionless
/// adapter (frictionless.hpp) both take from the model's `normal`.
template <class T>
struct NormalLaw {
  T force;                 ///< f_n, N
  T stiffness;             ///< d f_n / d delta, N/m
  T tangential_stiffness;  ///< no-slip k_t, N/m (the viscous damping's tangential scale)
};

/// The per-lane inputs the kernel gathers for a pair: centre kinematics, radii and the
/// kernel's previous normal and overlap.
template <class T>
struct PairInput {
  V3<T> branch;              ///< l, m
  T distance;                ///< |l|, m
  V3<T> centre_velocity;     ///< v2 - v1 (+ L l), m/s
  V3<T> omega_first;         ///< rad/s
  V3<T> omega_second;        ///< rad/s
  T radius_first;            ///< m
  T radius_second;           ///< m
  T effective_radius;        ///< R*, m
  T effective_mass;          ///< m*, kg
  V3<T> previous_normal;     ///< n at the last evaluation
  T previous_overlap;        ///< delta at the last evaluation, m
};

/// The kinematics of a pair. The lever arm from each centre to the contact point is
/// r - delta/2, so a rigidly rotating pair has zero relative velocity at the contact.
template <class T>
[[nodiscard]] inline PairKinematics<T> make_pair_kinematics(const PairInput<T>& in, double dt) {
  using namespace simd;
  PairKinematics<T> k;
  k.normal = scale(1.0 / in.distance, in.branch);
  k.overlap = in.radius_first + in.radius_second - in.distance;
  const T arm_first = in.radius_first - 0.5 * k.overlap;
  const T arm_second = in.radius_second - 0.5 * k.overlap;
  const V3<T> arm_spin = add(scale(arm_first, in.omega_first), scale(arm_second, in.omega_second));
  k.relative_velocity = sub(in.centre_velocity, cross(arm_spin, k.normal));
  k.twirl_angle = 0.5 * dot(add(in.omega_first, in.omega_second), k.normal) * dt;
  k.effective_radius = in.effective_radius;
  k.effective_mass = in.effective_mass;
  k.previous_normal = in.previous_normal;
  k.previous_overlap = in.previous_overlap;
  k.time_step = dt;
  return k;
}

/// Carry a tangential vector t (perpendicular to n_old) with the contact plane so the model is
/// objective: first the minimal rotation taking n_old to n_new (tumbling), then a rotation
/// about n_new by the pair's mean spin about the normal (twirling). Both are exact rotations
/// (the twirl in Cayley form, cos/sin of 2 atan(angle/2)), so |t| is preserved.
template <class T>
[[nodiscard]] inline V3<T> carry_with_contact_plane(const V3<T>& t_old, const V3<T>& n_old, const V3<T>& n_new,
                                                    T twirl_angle) {
  using namespace simd;
  // 1 / (1 + c) with c = 1 - e: a two-term series for the tiny per-step turns of a
  // quasi-static run (relative error < e^2 / 4 < 1e-16), the division otherwise (only
  // evaluated when some lane needs it).
  const T e = 1.0 - dot(n_old, n_new);
  const auto small_turn = e < 1e-8;
  T inv_one_plus_c = 0.5 * (1.0 + 0.5 * e);
  if (!all(small_turn)) inv_one_plus_c = select(small_turn, inv_one_plus_c, 1.0 / (2.0 - e));
  V3<T> t = axpy(t_old, -(dot(t_old, n_new) * inv_one_plus_c), add(n_old, n_new));
  const T h = 0.5 * twirl_angle;
  const T h2 = h * h;
  // 1 / (1 + h^2) likewise; |t| then changes by (1 - h^4)^2 - 1, below 1e-16 for h^2 < 1e-8.
  const auto small_twirl = h2 < 1e-8;
  T inv = 1.0 - h2;
  if (!all(small_twirl)) inv = select(small_twirl, inv, 1.0 / (1.0 + h2));
  const T cos_t = (1.0 - h2) * inv;
  const T sin_t = 2.0 * h * inv;
  return add(scale(cos_t, t), scale(sin_t, cross(n_new, t)));
}

// ---- scalar conveniences (tests, diagnostics, file I/O) -------------------------------------
[[nodiscard]] inline V3<double> to_v3(const Vec3& a) { return {a.x(), a.y(), a.z()}; }
[[nodiscard]] inline Vec3 to_vec3(const V3<double>& a) { return {a.x, a.y, a.z}; }

/// Kinematics of one pair from its branch vector l (m), the relative velocity of the centres
/// (v2 - v1 including the affine part L l, m/s), angular velocities (rad/s), radii (m), masses
/// (kg), the previous normal and overlap (m; <= 0 for a first touch) and dt (s).
[[nodiscard]] inline PairKinematics<double> make_kinematics(const Vec3& branch, const Vec3& centre_velocity,
                                                            const Vec3& omega_first, const Vec3& omega_second,
                                                            double radius_first, double radius_second, double mass_first,
                                                            double mass_second, double dt, const Vec3& previous_normal,
                                                            double previous_overlap) {
  PairInput<double> in;
  in.branch = to_v3(branch);
  in.distance = branch.norm();
  in.centre_velocity = to_v3(centre_velocity);
  in.omega_first = to_v3(omega_first);
  in.omega_second = to_v3(omega_second);
  in.radius_first = radius_first;
  in.radius_second = radius_second;
  in.effective_radius = radius_first * radius_second / (radius_first + radius_second);
  in.effective_mass = mass_first * mass_second / (mass_first + mass_second);
  in.previous_normal = to_v3(previous_normal);
  in.previous_overlap = previous_overlap;
  return make_pair_kinematics(in, dt);
}

}  // namespace graintrace::contact

namespace graintrace::contact {

/// Elastic energy stored in one contact, J.
struct ElasticEnergy {
  double normal = 0.0;      ///< normal spring energy, J
  double tangential = 0.0;  ///< tangential spring energy, J
};

}  // namespace graintrace::contact
