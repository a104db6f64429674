// Bit-identical checkpoint and restart of the kernel. A KernelImage is the whole state that the
// next steps of a Simulation read: the System in its current row order (particles, the contact
// store with history, flags, forces and the gather index, cell H and L, model parameters, step,
// time, energy ledger) and the Simulation's own state (time step, skin, neighbour-build reference
// positions and lattice, drift bound, rebuild and reorder counters, the started flag and the
// cached results of the last evaluation that the next step reads: stress sums, stiffness sum,
// mean normal force, kinetic energy, overlap monitor). Restoring it into a Simulation bound to a
// System with the same particles, model and options and stepping on gives the same bits as an
// uninterrupted run (tests/dem/test_checkpoint.cpp).
//
// The image is two flat maps of named arrays, so the I/O layer can write each entry as one HDF5
// dataset without knowing what it holds: doubles stay doubles; every integer (int32, uint8, bool)
// is widened to int64; a Vec3 is 3 doubles, a Quat 4 doubles (w, x, y, z), a Mat3 9 doubles in
// row-major order (H(0,0), H(0,1), ...). Names are "group/field"; see checkpoint.cpp for the list
// and "checkpoint/version" (integers) for its version.
//
// Cell controllers: IsotropicServo and TriaxialServo choose L from the current stress alone
// (their relative_error() is an output recomputed each step), so they carry no state to save.
// A controller that integrates over time would need its own entry here.
#pragma once
#include <graintrace/dem/simulation.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace graintrace::dem {

/// Everything needed to continue a run bit-identically (see the file comment).
struct KernelImage {
  std::map<std::string, std::vector<double>> reals;          ///< e.g. "particles/position" (3 per row)
  std::map<std::string, std::vector<std::int64_t>> integers;  ///< e.g. "particles/id", "simulation/step"
};

/// Version of the image layout, stored as integers["checkpoint/version"].
inline constexpr std::int64_t k_kernel_image_version = 2;  // 2: per-model history records, contact law by name, body damping

/// The state of `simulation` and its System, exactly.
[[nodiscard]] KernelImage capture(const Simulation& simulation);

/// Overwrite the System bound to `simulation` and the Simulation's state with `image`. The
/// Simulation must have been constructed on a System with the same particles (count), model
/// and options; throws bad_input naming the entry when an entry is missing, has the wrong
/// length, or the version, model or particle count differ.
void restore(Simulation& simulation, const KernelImage& image);

}  // namespace graintrace::dem
