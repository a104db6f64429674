// A simulated scene: particle state, the periodic cell, the shapes, the contact store and the
// contact model chosen for the run, plus the clock and the cumulative energy ledger. It is a
// plain aggregate so that the I/O layer can fill it from a file and write it back; the
// Simulation advances it.
#pragma once
#include <graintrace/contact/registry.hpp>
#include <graintrace/dem/contact_store.hpp>
#include <graintrace/dem/particles.hpp>
#include <graintrace/geom/periodic_cell.hpp>
#include <graintrace/geom/shape.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace graintrace::dem {

/// Cumulative energy terms since the ledger was started (DESIGN.md §3), J.
struct EnergyLedger {
  bool started = false;            ///< false until the first force evaluation records initial_energy
  double initial_energy = 0.0;     ///< kinetic + elastic energy when the ledger started, J
  double boundary_work = 0.0;      ///< work of the contact stress on the cell's deformation, -V tr(L sigma) dt, J
  double friction_work = 0.0;      ///< dissipated by Coulomb sliding, J
  double damping_work = 0.0;       ///< dissipated by viscous contact damping, J
  double local_damping_work = 0.0; ///< dissipated by Cundall local (non-viscous) damping, J
  double body_damping_work = 0.0;  ///< dissipated by body damping of the velocity fluctuations, J
  double rescale_work = 0.0;       ///< removed from tangential springs by the model's own history update, J
};

struct System {
  Particles particles;                   ///< the bodies
  geom::PeriodicCell cell;               ///< H and L
  geom::ShapeTable shapes;               ///< shapes the particles' species refer to
  ContactStore contacts;                 ///< neighbour pairs with their history
  contact::ContactLaw law = contact::make_law("hertz_mindlin", {}, "");  ///< contact model and parameters (set_law)
  double density = geom::k_quartz_density; ///< grain density, kg/m^3
  std::int64_t step = 0;                 ///< steps taken
  double time = 0.0;                     ///< simulated time, s
  EnergyLedger energy;                   ///< cumulative work and dissipation

  /// Set the contact law (a complete one: contact::make_law) and the contact store's history
  /// layout for its model; removes all contacts.
  void set_law(contact::ContactLaw new_law);

  /// Append a sphere of radius r (m) at x with mass and inertia from the density; returns its row.
  std::size_t add_sphere(std::int64_t id, double radius, const Vec3& position);
  /// Append a particle of shape `species` (an index into `shapes`) scaled by its nominal radius
  /// `size` (m), centre of mass at x, orientation q (body principal frame to world), with the
  /// union's mass and inertia from the density; returns its row. Particles::inertia holds the
  /// mean principal moment (the kernel takes the principal moments from the shape table).
  std::size_t add_particle(std::int64_t id, std::int32_t species, double size, const Vec3& position,
                           const Quat& orientation = Quat::Identity());
};

/// Where the member spheres of a scene's particles are. Contacts are between members: body b's
/// members are rows [begin[b], begin[b+1]) in shape order, so in a sphere-only scene a member
/// row is the body row.
struct MemberLayout {
  std::vector<std::int32_t> begin;  ///< bodies + 1 offsets
  std::vector<std::int32_t> body;   ///< body row of each member
  std::vector<std::int32_t> index;  ///< index of the member within its shape
  std::vector<double> radius;       ///< member radius, m
  std::vector<Vec3> offset;         ///< centre in the body's principal frame about its centre of mass, m
  [[nodiscard]] std::size_t size() const { return body.size(); }
};
/// The member layout of `system` for its current row order.
[[nodiscard]] MemberLayout member_layout(const System& system);
/// World position x_b + R(q_b) s of every member (positions as stored, not wrapped), m.
[[nodiscard]] std::vector<Vec3> member_positions(const System& system, const MemberLayout& layout);

/// One touching contact, identified by stable particle ids (first_id < second_id), in the
/// form the state and snapshot files use.
struct ContactRecord {
  std::int64_t first_id;           ///< id of the first particle
  std::int64_t second_id;          ///< id of the second particle
  std::int32_t first_sub = 0;      ///< member (sub-sphere) index within the first particle's shape
  std::int32_t second_sub = 0;     ///< member index within the second particle's shape
  Vec3i image;                     ///< image n: l = x_second + H n - x_first (positions as stored)
  Vec3 branch;                     ///< l, m, between the particles' centres
  Vec3 normal;                     ///< unit normal, first to second
  double overlap;                  ///< m
  double normal_force;             ///< elastic normal force, N
  Vec3 force;                      ///< total force of first on second, N
  Vec3 tangential_force;           ///< stored elastic tangential force on second, N
  Vec3 tangential_displacement;    ///< equivalent elastic tangential displacement -f_t / k_t (no-slip k_t), m
  bool sliding;                    ///< at the Coulomb limit
  std::vector<double> history;     ///< the model's history record, odd fields signed for first_id < second_id
};

/// The touching contacts, ordered by (first_id, second_id, first_sub, second_sub).
[[nodiscard]] std::vector<ContactRecord> contact_records(const System& system);

/// Seed the contacts (e.g. from a state file) before the first step: each record's pair gets
/// its normal, overlap, normal force, sliding flag and the model's history record. Unknown ids
/// or a record of the wrong width throw bad_input.
void restore_contacts(System& system, const std::vector<ContactRecord>& records);

}  // namespace graintrace::dem
