// gt-xdmf's library side: an XDMF 3 description of a triax file's snapshots so ParaView opens
// each snapshot as a time step, and the final state (the end of the run) as the last one.
// The Domain holds three temporal collections whose grids keep one name at every time step:
// "particles" (a Polyvertex with explicit connectivity, one vertex per particle: radius,
// velocity, angular velocity, id; the Point Gaussian or Glyph filter draws spheres scaled by
// radius), "contacts" (2-node polylines carrying the normal and tangential forces, the
// sliding flag and normal_force_ratio = f_n / <f_n> of the time step, > 1 for the strong
// network; absent at a time step without contacts) and "cell" (the periodic cell's 12 edges
// as lines, an outline that hides nothing). Every grid carries axial_strain (-eps11), step
// and time as field data (Center="Grid"). In ParaView 5.11 only the Xdmf Reader (XDMFReader,
// the XDMF 2 reader, which reads this file) names the blocks particles, contacts and cell;
// Xdmf3ReaderT labels them Block0..2 (same order) and Xdmf3ReaderS merges them into one.
//
// Paths: the sidecar is referenced by file name (it must stay beside the XDMF) and the triax
// file by a path relative to the XDMF's folder, so the run folder can move as a whole but the
// XDMF's folder cannot move alone. Beside them, <stem>_paraview.py opens the XDMF with the
// Xdmf Reader: spheres sized by radius, every contact a thin line and the strong ones
// (normal_force_ratio > 1) thick, coloured by normal force, the cell outline, a strain label,
// at the last time step; `paraview <stem>_paraview.py` in the GUI, `pvpython ... --screenshot
// PATH` for a PNG (headless: under xvfb-run, Debian's ParaView renders through X only). The
// GUI runs a script without __file__, so the script also looks in the folder it was written
// to (an absolute path in it) and the current folder.
//
// The triax file is read-only and referenced in place (relative path) for every per-particle
// and per-contact array. What it does not hold goes into a small sidecar HDF5 file
// (<xdmf>.h5, written atomically before the XDMF): per snapshot, `nodes` = the particle
// positions followed by one image-shifted copy of the second particle of every contact that
// crosses the periodic boundary (x_second + H n), and `connectivity` = row indices into
// `nodes` (ids mapped to rows, so any row order works), so contact lines stay short;
// `point_connectivity` is 0..P-1 and `cell_nodes` the 8 corners of the cell; the final
// state's arrays are under /final. A scene of sphere clusters draws every member sphere: the
// particles grid then has one vertex per member, from the sidecar's member_position (x +
// R(q) r s_k, the members in the shape's principal frame as the engine moves them),
// member_radius, the particle's velocities and id repeated per member, and member_index;
// contact lines still join the particles' centres.
#pragma once
#include <filesystem>
#include <string>

#include "graintrace/core/app.hpp"

namespace graintrace::report {

struct XdmfOptions {
  std::string time_value = "time";  ///< what ParaView's time is: "time" (s) or "strain" (-eps11)
};

struct XdmfSummary {
  std::size_t snapshots = 0;        ///< time steps written
  std::size_t contacts = 0;         ///< contact lines over all snapshots
  std::size_t image_nodes = 0;      ///< image-shifted nodes over all snapshots
  std::filesystem::path sidecar;    ///< the helper HDF5 file
  std::filesystem::path script;     ///< the pvpython script (<stem>_paraview.py)
  bool final_state = false;         ///< the final state is the last time step (later than every snapshot)
  bool member_spheres = false;      ///< sphere clusters: one vertex per member sphere
};

/// Writes `xdmf`, its sidecar and the pvpython script for the snapshots of `triax`.
XdmfSummary write_xdmf(const std::filesystem::path& triax, const std::filesystem::path& xdmf, const XdmfOptions& options,
                       const Provenance& provenance);

}  // namespace graintrace::report
