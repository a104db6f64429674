// Packings from other tools and by hand:
// - CSV with a header naming columns x, y, z, radius (required) and vx, vy, vz, wx, wy, wz
//   (optional); '#' starts a comment line; the cell is given separately.
// - LAMMPS data files (atom_style sphere: "id type diameter density x y z [ix iy iz]", an
//   optional Velocities section "id vx vy vz wx wy wz", orthogonal or triclinic boxes).
// And the way back: a LAMMPS data file of a packing, so LAMMPS can run the same scene.
#pragma once
#include <filesystem>
#include <vector>

#include "graintrace/core/app.hpp"
#include "graintrace/io/particles.hpp"

namespace graintrace::packing {

/// Reads a CSV particle list; `cell` holds 3 edge lengths (box from the origin) or 9 values of H
/// row-major. Errors name file:line and column. Positions are wrapped into the cell.
[[nodiscard]] io::ParticleData read_particle_csv(const std::filesystem::path& path, const std::vector<double>& cell,
                                                 double density);
/// Reads a LAMMPS data file; errors name file:line.
[[nodiscard]] io::ParticleData read_lammps_data(const std::filesystem::path& path);
/// LAMMPS data file text (atom_style sphere, units si) of a packing of spheres. The cell must be
/// lower-triangular in LAMMPS's sense (a along x, b in the xy plane) up to a rotation we do not
/// apply: throws bad_input otherwise.
[[nodiscard]] std::string lammps_data_text(const io::ParticleData& particles);

/// Wraps every position into the cell [0,1)^3 in fractional coordinates.
void wrap_positions(io::ParticleData& particles);

}  // namespace graintrace::packing

namespace graintrace::packing {
/// Refuses (bad_input naming `source`) particles no packing can have: a cell that is not
/// finite or has no volume, a radius not in (0, half the cell width), a non-finite position or
/// velocity, a solid fraction above 1. write_packing_file checks every packing with it.
void check_plausible(const io::ParticleData& particles, const std::string& source);

/// How a packing was made, for /generation.
struct Generation {
  std::string method;            ///< "random", "csv" or "lammps"
  std::string size_distribution; ///< distribution name ("" for imports)
  std::int64_t seed = 0;         ///< RNG seed (0 for imports)
};
/// Writes a packing file (schema graintrace.packing) atomically, with provenance.
void write_packing_file(const std::filesystem::path& path, const io::ParticleData& particles,
                        const Generation& generation, const Provenance& provenance, double wall_seconds);
}  // namespace graintrace::packing
