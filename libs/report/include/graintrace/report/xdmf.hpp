// gt-xdmf's library side: an XDMF 3 description of a triax file's snapshots so ParaView opens
// each snapshot as a time step — particles as points (radius, velocity, angular velocity, id:
// the Point Gaussian or Glyph filter draws spheres scaled by radius), contacts as 2-node
// polylines carrying the normal and tangential forces, and the periodic box as a hexahedron.
//
// The triax file is read-only and referenced in place (relative path) for every per-particle
// and per-contact array. What it does not hold goes into a small sidecar HDF5 file
// (<xdmf>.h5, written atomically before the XDMF): per snapshot, `nodes` = the particle
// positions followed by one image-shifted copy of the second particle of every contact that
// crosses the periodic boundary (x_second + H n), and `connectivity` = row indices into
// `nodes` (ids mapped to rows, so any row order works), so contact lines stay short;
// `box_nodes` holds the 8 corners of the cell.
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
};

/// Writes `xdmf` (and its sidecar) for the snapshots of `triax`.
XdmfSummary write_xdmf(const std::filesystem::path& triax, const std::filesystem::path& xdmf, const XdmfOptions& options,
                       const Provenance& provenance);

}  // namespace graintrace::report
