// The contact store: the Verlet neighbour list of candidate pairs (within the sum of radii
// plus the skin), each with the geometry of its last evaluation, the model's per-contact
// history (a record of history_width doubles laid out by the model's HistoryField list,
// contiguous for all pairs) and its latest force, plus the per-body index used for the
// deterministic gather. Pairs are sorted by (first, second) with first < second (rows); a
// pair's state survives neighbour rebuilds and spatial reordering.
#pragma once
#include <graintrace/contact/law.hpp>
#include <graintrace/geom/vector.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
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
  std::vector<geom::Vec3> normal;                  ///< unit normal at the last touching evaluation, first to second
  std::vector<double> overlap;                     ///< overlap at the last evaluation, m (0: not touching)
  std::vector<double> history;                     ///< the model's records, history_width doubles per pair
  std::vector<geom::Vec3> force;                   ///< force of first on second at the last evaluation, N
  std::vector<geom::Vec3> torque_first;            ///< torque on first about its centre, N m
  std::vector<geom::Vec3> torque_second;           ///< torque on second about its centre, N m
  std::vector<double> normal_force;                ///< elastic normal force (last touching value), N
  std::vector<double> normal_stiffness;            ///< tangent normal stiffness at the last evaluation, N/m (0: apart)
  std::vector<std::uint8_t> flags;                 ///< ContactFlag bits

  std::vector<std::int32_t> first_begin;   ///< pairs with body b first: [first_begin[b], first_begin[b+1])
  std::vector<std::int32_t> second_begin;  ///< CSR offsets into second_pairs, size bodies + 1
  std::vector<std::int32_t> second_pairs;  ///< pair indices with body b second, ascending

  [[nodiscard]] std::size_t size() const { return first.size(); }
  [[nodiscard]] bool touching(std::size_t pair) const { return (flags[pair] & k_touching) != 0; }
  /// Doubles in one pair's history record.
  [[nodiscard]] std::size_t history_width() const { return history_fields_width_; }
  [[nodiscard]] std::span<const contact::HistoryField> history_fields() const { return history_fields_; }
  /// Set the model's history layout; removes all pairs.
  void set_history_layout(std::span<const contact::HistoryField> fields);
  [[nodiscard]] double* history_of(std::size_t pair) { return history.data() + pair * history_fields_width_; }
  [[nodiscard]] const double* history_of(std::size_t pair) const { return history.data() + pair * history_fields_width_; }

  /// Remove all pairs (history included).
  void clear();
  /// Resize the per-pair arrays to n pairs (new pairs zeroed).
  void resize(std::size_t n);
  /// Copy pair `from_pair` of `from` (same layout) into pair `to_pair`: everything but the pair's identity.
  void copy_state(const ContactStore& from, std::size_t from_pair, std::size_t to_pair);
  /// Exchange the roles of first and second of a pair (after reordering): every vector
  /// defined "first to second" or "first on second" and every odd history field changes sign.
  void reverse(std::size_t pair);

 private:
  std::span<const contact::HistoryField> history_fields_;
  std::size_t history_fields_width_ = 0;
};

}  // namespace graintrace::dem
