// The contact store: the Verlet neighbour list of candidate pairs (within the sum of radii
// plus the skin), each with its persistent per-contact history and its latest force, plus the
// per-body index used for the deterministic gather. Pairs are sorted by (first, second) with
// first < second (rows); a pair's history survives neighbour rebuilds and spatial reordering.
#pragma once
#include <graintrace/contact/kinematics.hpp>
#include <graintrace/geom/vector.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace graintrace::dem {

/// Bits of ContactStore::flags.
enum ContactFlag : std::uint8_t {
  k_touching = 1,  ///< overlap > 0 at the last evaluation
  k_sliding = 2,   ///< at the Coulomb limit
  k_strong = 4,    ///< normal force above the strong threshold (kept only while events are on)
};

/// Image index (0..26) of the lattice shift n with components in {-1, 0, 1}.
[[nodiscard]] constexpr std::uint8_t image_index(int a, int b, int c) {
  return static_cast<std::uint8_t>((a + 1) + 3 * (b + 1) + 9 * (c + 1));
}
/// The lattice shift n of image index k.
[[nodiscard]] inline geom::Vec3i image_shift(std::uint8_t k) {
  return {k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1};
}

struct ContactStore {
  std::vector<std::int32_t> first;                 ///< row of the first body (first < second)
  std::vector<std::int32_t> second;                ///< row of the second body
  std::vector<std::uint8_t> image;                 ///< image index of n: l = x_second + H n - x_first
  std::vector<contact::ContactHistory> history;    ///< the model's per-contact state
  std::vector<geom::Vec3> force;                   ///< force of first on second at the last evaluation, N
  std::vector<geom::Vec3> torque_first;            ///< torque on first about its centre, N m
  std::vector<geom::Vec3> torque_second;           ///< torque on second about its centre, N m
  std::vector<double> normal_force;                ///< elastic normal force (last touching value), N
  std::vector<std::uint8_t> flags;                 ///< ContactFlag bits

  std::vector<std::int32_t> first_begin;   ///< pairs with body b first: [first_begin[b], first_begin[b+1])
  std::vector<std::int32_t> second_begin;  ///< CSR offsets into second_pairs, size bodies + 1
  std::vector<std::int32_t> second_pairs;  ///< pair indices with body b second, ascending

  [[nodiscard]] std::size_t size() const { return first.size(); }
  [[nodiscard]] bool touching(std::size_t pair) const { return (flags[pair] & k_touching) != 0; }
  /// Remove all pairs (history included).
  void clear();
  /// Resize the per-pair arrays to n pairs (new pairs zeroed).
  void resize(std::size_t n);
};

}  // namespace graintrace::dem
