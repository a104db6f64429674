// Internals of the kernel shared by simulation.cpp and neighbour.cpp: the fixed chunk sizes
// that make every reduction independent of the thread count, the per-chunk partial sums and
// Cundall's local damping.
#pragma once
#include <graintrace/dem/events.hpp>
#include <graintrace/geom/vec3_ops.hpp>
#include <graintrace/geom/vector.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace graintrace::dem::detail {

/// Pairs per reduction chunk. The threads split the force loop at chunk boundaries, so a chunk
/// is the grain of their balance: 1024 left the paper scene's 23 chunks split 12 to 11 (about
/// 15 % more work on one thread); 256 (91 chunks) balances within about 2 % and made two
/// threads 3 % faster (bench/results/2026-12-25-two-thread-losses.md).
inline constexpr std::size_t k_pair_chunk = 256;
inline constexpr std::size_t k_body_chunk = 512;   ///< bodies per reduction chunk

/// Constants of a listed pair, computed at each neighbour build from the bodies' radii and masses.
struct PairConstants {
  double effective_radius;    ///< R* = r1 r2 / (r1 + r2), m
  double effective_mass;      ///< m* = m1 m2 / (m1 + m2), kg
  double inverse_min_radius;  ///< 1 / min(r1, r2), 1/m (overlap ratio for blow-up detection)
};

/// A pair's terms on its second row, stored in the gather's order (slot k of second_pairs),
/// so the gather reads them in sequence instead of through the pair index.
struct SecondTerms {
  geom::Vec3 force;      ///< force on the second row, N
  geom::Vec3 torque;     ///< torque on the second row, N m
  double stiffness;      ///< the pair's k_n, N/m
};

/// Partial sums of the force loop over one chunk of pairs.
struct PairChunk {
  geom::Mat3 contact_sum;          ///< sum l (x) f, N m
  double friction_work;            ///< J
  double rescale_work;             ///< J
  double damping_work;             ///< J
  double normal_force_sum;         ///< N
  double stiffness_sum;            ///< sum k_n |l|^2, N m
  std::int64_t touching;           ///< touching pairs
  double max_ratio;                ///< largest overlap / smaller radius
  std::int64_t max_pair;           ///< the pair holding it
  std::vector<ContactEvent> events;///< events of this chunk, in pair order
  // Scratch: the chunk's touching pairs with their branch vectors, and events tagged by pair
  // (the two passes emit them out of pair order; merged at the end).
  std::vector<std::int32_t> touching_pairs;
  std::vector<double> branch_x, branch_y, branch_z, distance2;
  std::vector<std::pair<std::size_t, ContactEvent>> tagged_events;
  void reset() {
    contact_sum.setZero();
    friction_work = 0.0;
    rescale_work = 0.0;
    damping_work = 0.0;
    normal_force_sum = 0.0;
    stiffness_sum = 0.0;
    touching = 0;
    max_ratio = 0.0;
    max_pair = -1;
    events.clear();
  }
};

/// Partial sums of a body loop over one chunk of bodies.
struct BodyChunk {
  geom::Mat3 kinetic_sum;   ///< sum m v' (x) v', J
  double kinetic_energy;    ///< J
  double local_work;        ///< local damping dissipation, J
  double body_work;         ///< body damping dissipation, J
  double max_drift2;        ///< largest squared non-affine displacement since the build, m^2
  geom::Mat3 branch_correction;  ///< clusters: -sum over members of arm (x) member force, N m
};

/// Adds m v (x) v to `upper`, the upper triangle of a symmetric sum (xx, xy, xz, yy, yz, zz).
inline void add_kinetic_tensor(double (&upper)[6], double m, const geom::Vec3& v) {
  const geom::Vec3 mv = geom::scale3(m, v);
  upper[0] += mv.x() * v.x();
  upper[1] += mv.x() * v.y();
  upper[2] += mv.x() * v.z();
  upper[3] += mv.y() * v.y();
  upper[4] += mv.y() * v.z();
  upper[5] += mv.z() * v.z();
}

/// The symmetric matrix of an upper triangle written by add_kinetic_tensor.
inline geom::Mat3 symmetric_from_upper(const double (&upper)[6]) {
  geom::Mat3 out;
  out << upper[0], upper[1], upper[2], upper[1], upper[3], upper[4], upper[2], upper[4], upper[5];
  return out;
}

/// Cundall local damping: f_k -= alpha |f_k| sign(v_k); returns the work it dissipates over
/// a (half) kick of duration h, alpha sum_k |f_k| |v_k| h, J.
/// Branch-free (the sign of v is unpredictable): damp * sign(v) is exactly +-damp or +0.
inline double local_damping(geom::Vec3& f, const geom::Vec3& v, double alpha, double h) {
  double work = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double damp = alpha * std::abs(f[k]);
    work += damp * std::abs(v[k]) * h;
    const double sign = static_cast<double>(static_cast<int>(v[k] > 0.0) - static_cast<int>(v[k] < 0.0));
    f[k] -= damp * sign;
  }
  return work;
}

/// Body damping of a translational fluctuation: f -= c v; returns the work it dissipates over a
/// (half) kick of duration h, c |v|^2 h, J.
inline double body_damping(geom::Vec3& f, const geom::Vec3& v, double coefficient, double h) {
  f -= coefficient * v;
  return coefficient * v.squaredNorm() * h;
}

}  // namespace graintrace::dem::detail
