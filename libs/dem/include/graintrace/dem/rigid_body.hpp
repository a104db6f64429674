// Rotation of rigid bodies: the orientation update of one step and the conversions between the
// world-frame angular velocity the kernel stores and the angular momentum it integrates.
//
// Scheme. Velocity Verlet on the angular momentum L (world frame): half kick L += (dt/2) T,
// free rotation of the orientation over dt, half kick. For a body with isotropic inertia (the
// sphere, and the paper's octahedral cluster by its cubic symmetry) the free rotation is exact:
// omega = L / I is constant, so q <- exp(dt omega / 2) q, a rotation by |omega| dt about omega.
// For a body with distinct principal moments the free rotor is split into exact rotations about
// the body's principal axes, R1(h/2) R2(h/2) R3(h) R2(h/2) R1(h/2) (Dullweber, Leimkuhler &
// McLachlan 1997, J. Chem. Phys. 107:5840; the NO_SQUISH scheme of Miller et al. 2002, J. Chem.
// Phys. 116:8649, is the same splitting written on quaternions): each sub-step turns the body by
// h pi_k / I_k about its axis k (pi = R^T L, the body-frame momentum), so the world L is untouched
// (|L| exact), the map is symplectic and time-reversible, and the kinetic energy error stays
// bounded at O(h^2) (tests/dem/test_rigid_body.cpp).
#pragma once
#include <graintrace/geom/vector.hpp>

#include <cmath>

namespace graintrace::dem::rigid {

using geom::Mat3;
using geom::Quat;
using geom::Vec3;

/// World-frame inertia tensor R diag(I) R^T of a body with principal moments I, kg m^2.
[[nodiscard]] inline Mat3 world_inertia(const Quat& q, const Vec3& principal_moments) {
  const Mat3 r = q.toRotationMatrix();
  return r * principal_moments.asDiagonal() * r.transpose();
}

/// Angular momentum R diag(I) R^T omega, world frame, kg m^2/s.
[[nodiscard]] inline Vec3 angular_momentum(const Quat& q, const Vec3& principal_moments, const Vec3& omega) {
  const Mat3 r = q.toRotationMatrix();
  return r * principal_moments.cwiseProduct(r.transpose() * omega);
}

/// Angular velocity R diag(1/I) R^T L, world frame, rad/s.
[[nodiscard]] inline Vec3 angular_velocity(const Quat& q, const Vec3& principal_moments, const Vec3& momentum) {
  const Mat3 r = q.toRotationMatrix();
  return r * (r.transpose() * momentum).cwiseQuotient(principal_moments);
}

/// Rotational kinetic energy (1/2) omega . R diag(I) R^T omega, J.
[[nodiscard]] inline double rotational_energy(const Quat& q, const Vec3& principal_moments, const Vec3& omega) {
  const Vec3 body = q.toRotationMatrix().transpose() * omega;
  return 0.5 * body.dot(principal_moments.cwiseProduct(body));
}

/// q <- exp(h omega / 2) q: the exact orientation after rotating at constant omega (world frame)
/// for a time h, normalised.
inline void rotate_at_constant_spin(Quat& q, const Vec3& omega, double h) {
  const double angle = omega.norm() * h;
  if (angle == 0.0) return;
  q = (Quat(Eigen::AngleAxisd(angle, omega / omega.norm())) * q).normalized();
}

/// Torque-free rotation over h of a body with principal moments I and world angular momentum L
/// (conserved): the symmetric splitting R1(h/2) R2(h/2) R3(h) R2(h/2) R1(h/2) about the body axes.
inline void free_rotation(Quat& q, const Vec3& momentum, const Vec3& principal_moments, double h) {
  constexpr int axes[5] = {0, 1, 2, 1, 0};
  constexpr double fractions[5] = {0.5, 0.5, 1.0, 0.5, 0.5};
  for (int s = 0; s < 5; ++s) {
    const int k = axes[s];
    const Vec3 body = q.toRotationMatrix().transpose() * momentum;
    const double angle = fractions[s] * h * body[k] / principal_moments[k];
    q = (q * Quat(Eigen::AngleAxisd(angle, Vec3::Unit(k)))).normalized();
  }
}

}  // namespace graintrace::dem::rigid
