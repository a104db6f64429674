// A simulated scene: particle state, the periodic cell, the shapes, the contact store and the
// contact model chosen for the run, plus the clock and the cumulative energy ledger. It is a
// plain aggregate so that the I/O layer can fill it from a file and write it back; the
// Simulation advances it.
#pragma once
#include <graintrace/contact/material.hpp>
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
};

struct System {
  Particles particles;                   ///< the bodies
  geom::PeriodicCell cell;               ///< H and L
  geom::ShapeTable shapes;               ///< shapes the particles' species refer to
  ContactStore contacts;                 ///< neighbour pairs with their history
  std::string model = "hertz_mindlin";   ///< contact model, a registry name
  contact::ContactParams contact_params; ///< material, friction, damping, linear stiffnesses
  std::int64_t step = 0;                 ///< steps taken
  double time = 0.0;                     ///< simulated time, s
  EnergyLedger energy;                   ///< cumulative work and dissipation

  /// Append a sphere of radius r (m) at x with mass and inertia from the material density;
  /// returns its row.
  std::size_t add_sphere(std::int64_t id, double radius, const Vec3& position);
};

/// One touching contact, identified by stable particle ids (first_id < second_id), in the
/// form the state and snapshot files use.
struct ContactRecord {
  std::int64_t first_id;           ///< id of the first particle
  std::int64_t second_id;          ///< id of the second particle
  Vec3i image;                     ///< image n: l = x_second + H n - x_first (positions as stored)
  Vec3 branch;                     ///< l, m
  Vec3 normal;                     ///< unit normal, first to second
  double overlap;                  ///< m
  double normal_force;             ///< elastic normal force, N
  Vec3 force;                      ///< total force of first on second, N
  Vec3 tangential_force;           ///< stored elastic tangential force on second, N
  Vec3 tangential_displacement;    ///< elastic tangential displacement -f_t / k_t (model history), m
  bool sliding;                    ///< at the Coulomb limit
};

/// The touching contacts, ordered by (first_id, second_id).
[[nodiscard]] std::vector<ContactRecord> contact_records(const System& system);

/// Seed contact history (e.g. from a state file) before the first step: each record's pair
/// gets its tangential state from `tangential_displacement` (f_t = -k_t u at the record's
/// overlap), or from `tangential_force` when `use_force` is true. Unknown ids throw bad_input.
void restore_contacts(System& system, const std::vector<ContactRecord>& records, bool use_force = false);

}  // namespace graintrace::dem
