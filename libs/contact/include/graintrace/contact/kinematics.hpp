// What a contact model sees of a pair in one step (ContactKinematics), what it remembers
// between steps (ContactHistory) and what it returns (ContactOutput), plus the objectivity
// rotation that carries the stored tangential vector with the contact plane.
//
// Conventions: the pair is (first, second); the branch vector l = x_second + H n - x_first
// points from first to second and the unit normal is n = l / |l|. The force returned is the
// force that `first` exerts on `second` (DESIGN.md §3), repulsive along +n. The relative
// velocity is that of second's surface relative to first's at the contact point.
#pragma once
#include <graintrace/geom/vec3_ops.hpp>
#include <graintrace/geom/vector.hpp>

#include <cmath>

namespace graintrace::contact {

using geom::Vec3;

/// Geometry and motion of a touching pair in one step.
struct ContactKinematics {
  Vec3 normal;              ///< unit normal n, from first to second
  double overlap;           ///< delta = r1 + r2 - |l|, m (> 0 when touching)
  Vec3 relative_velocity;   ///< velocity of second's surface relative to first's at the contact, m/s
  double twirl_angle;       ///< rotation of the contact plane about n in this step: (w1 + w2)/2 . n dt, rad
  double effective_radius;  ///< R* = r1 r2 / (r1 + r2), m
  double effective_mass;    ///< m* = m1 m2 / (m1 + m2), kg
  double time_step;         ///< dt over which the tangential increment is taken, s (0: no increment)
};

/// The state a contact carries between steps (the incremental models' history).
struct ContactHistory {
  Vec3 tangential_force = Vec3::Zero();  ///< elastic tangential force on second, in the current contact plane, N
  Vec3 normal = Vec3::Zero();            ///< contact normal when last evaluated (for the tumbling rotation), 1
  double overlap = 0.0;                  ///< overlap when last evaluated, m (<= 0: not touching)
};

/// A model's result for one touching pair in one step.
struct ContactOutput {
  Vec3 force;             ///< total force of first on second (elastic + viscous), N
  double normal_force;    ///< elastic normal force, N (>= 0)
  double normal_stiffness;///< tangent normal stiffness d f_n / d delta, N/m
  double friction_work;   ///< work dissipated by Coulomb sliding in this step, J
  double damping_work;    ///< work dissipated by viscous damping in this step, J
  bool sliding;           ///< true at the Coulomb limit
};

/// Elastic energy stored in one contact, J.
struct ElasticEnergy {
  double normal = 0.0;      ///< normal spring energy, J
  double tangential = 0.0;  ///< tangential spring energy, J
};

/// The kinematics of a pair whose |l| (m), R* and m* the caller already has (the kernel keeps
/// R* and m* per pair and |l| from its distance test). Arguments as for make_kinematics.
[[nodiscard]] inline ContactKinematics make_pair_kinematics(const Vec3& branch, double distance,
                                                            const Vec3& centre_velocity, const Vec3& omega_first,
                                                            const Vec3& omega_second, double radius_first,
                                                            double radius_second, double effective_radius,
                                                            double effective_mass, double dt) {
  using namespace geom;
  ContactKinematics k;
  k.normal = scale3(1.0 / distance, branch);
  k.overlap = radius_first + radius_second - distance;
  const double arm_first = radius_first - 0.5 * k.overlap;
  const double arm_second = radius_second - 0.5 * k.overlap;
  const Vec3 arm_spin = add3(scale3(arm_first, omega_first), scale3(arm_second, omega_second));
  k.relative_velocity = sub3(centre_velocity, cross3(arm_spin, k.normal));
  k.twirl_angle = 0.5 * dot3(add3(omega_first, omega_second), k.normal) * dt;
  k.effective_radius = effective_radius;
  k.effective_mass = effective_mass;
  k.time_step = dt;
  return k;
}

/// Build the kinematics of a pair from its branch vector l (m), the relative velocity of the
/// centres (v2 - v1 including the affine part L l, m/s), angular velocities (rad/s), radii (m)
/// and masses (kg). The lever arm from each centre to the contact point is r - delta/2, so a
/// rigidly rotating pair has zero relative velocity at the contact.
[[nodiscard]] inline ContactKinematics make_kinematics(const Vec3& branch, const Vec3& centre_velocity,
                                                       const Vec3& omega_first, const Vec3& omega_second,
                                                       double radius_first, double radius_second,
                                                       double mass_first, double mass_second, double dt) {
  return make_pair_kinematics(branch, std::sqrt(geom::norm2(branch)), centre_velocity, omega_first, omega_second,
                              radius_first, radius_second, radius_first * radius_second / (radius_first + radius_second),
                              mass_first * mass_second / (mass_first + mass_second), dt);
}

/// Carry a tangential vector t (perpendicular to n_old) with the contact plane so the model is
/// objective: first the minimal rotation taking n_old to n_new (tumbling), then a rotation
/// about n_new by the pair's mean spin about the normal (twirling). Both are exact rotations
/// (the twirl in Cayley form, cos/sin of 2 atan(angle/2)), so |t| is preserved.
inline void carry_with_contact_plane(Vec3& t, const Vec3& n_old, const Vec3& n_new, double twirl_angle) {
  using namespace geom;
  // 1 / (1 + c) with c = 1 - e: a two-term series for the tiny per-step turns of a
  // quasi-static run (relative error < e^2 / 4 < 1e-16), the division otherwise.
  const double e = 1.0 - dot3(n_old, n_new);
  const double inv_one_plus_c = e < 1e-8 ? 0.5 * (1.0 + 0.5 * e) : 1.0 / (2.0 - e);
  t = axpy3(t, -(dot3(t, n_new) * inv_one_plus_c), add3(n_old, n_new));
  const double h = 0.5 * twirl_angle;
  const double h2 = h * h;
  // 1 / (1 + h^2) likewise; |t| then changes by (1 - h^4)^2 - 1, below 1e-16 for h^2 < 1e-8.
  const double inv = h2 < 1e-8 ? 1.0 - h2 : 1.0 / (1.0 + h2);
  const double cos_t = (1.0 - h2) * inv;
  const double sin_t = 2.0 * h * inv;
  t = add3(scale3(cos_t, t), scale3(sin_t, cross3(n_new, t)));
}

}  // namespace graintrace::contact
