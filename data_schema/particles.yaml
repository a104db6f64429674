# Fragment shared by packing and state files: particles in a periodic cell and their shapes.
schema: graintrace.particles
version: 1
abstract: true
description: >
  Particles in a periodic (triclinic) cell, following H5MD where it fits: /particles/all holds
  one row per particle; /particles/all/box/edges holds the lattice vectors as ROWS (H5MD), so
  the cell matrix H (lattice vectors as columns) is its transpose. Positions are Cartesian and
  wrapped into the cell. Velocities are fluctuations about the cell's affine field L x. Each
  particle is an instance of a shape from /shapes, scaled by its `radius` (for a sphere, its
  radius; for a cluster, its nominal radius r, the factor its unit-size shape is scaled by);
  /shapes lists each shape's sub-spheres in a body frame of unit size, in CSR form
  (sphere_offset[s] .. sphere_offset[s+1]); shape 0 is always the unit sphere. For a cluster,
  `position` is the centre of mass of the union of its sub-spheres (overlaps counted once),
  `mass` is density x union volume x r^3, and `orientation` turns the shape's principal frame
  about that centre into the world frame, so sub-sphere k sits at
  position + R(orientation) A^T (c_k - g) r, with g and A the unit shape's centre of mass and
  principal axes (for the octahedral cluster "cluster7" g = 0 and A = I: position + R c_k r).
  gt-pack's cluster7 uses Kuhn's DEMPLA inputs: central radius 0.8, six satellites of radius
  0.6 at 0.64 on +-x, +-y, +-z, in units of r, with r = half the size drawn from the size
  distribution (outer diameter 1.24 D, volume-equivalent diameter 1.033 D).
  Ids are stable across stages; row order may change.
dimensions:
  N: particles
  S: shapes
  S1: shapes + 1
  K: sub-spheres over all shapes
groups:
  /particles/all/box:
    attributes:
      dimension: {type: int64}
      boundary: {type: string, shape: [3]}
datasets:
  /particles/all/box/edges: {dtype: float64, shape: [3, 3], unit: m, description: "lattice vectors as rows (H transposed)"}
  /particles/all/id: {dtype: int64, shape: [N], unit: "", description: "stable particle id"}
  /particles/all/species: {dtype: int32, shape: [N], unit: "", description: "shape index into /shapes"}
  /particles/all/radius: {dtype: float64, shape: [N], unit: m, description: "size the unit shape is scaled by (sphere radius)"}
  /particles/all/mass: {dtype: float64, shape: [N], unit: kg, description: "particle mass"}
  /particles/all/position: {dtype: float64, shape: [N, 3], unit: m, description: "centre of mass, wrapped into the cell"}
  /particles/all/orientation: {dtype: float64, shape: [N, 4], unit: "1", description: "unit quaternion (w, x, y, z), body to world"}
  /particles/all/velocity: {dtype: float64, shape: [N, 3], unit: m s-1, description: "velocity fluctuation about L x"}
  /particles/all/angular_velocity: {dtype: float64, shape: [N, 3], unit: rad s-1, description: "angular velocity, world frame"}
  /shapes/name: {dtype: string, shape: [S], unit: "", description: "shape names (sphere, cluster7, ...)"}
  /shapes/sphere_offset: {dtype: int64, shape: [S1], unit: "", description: "CSR offsets into the sub-sphere lists"}
  /shapes/sphere_center: {dtype: float64, shape: [K, 3], unit: "1", description: "sub-sphere centres, body frame, unit size"}
  /shapes/sphere_radius: {dtype: float64, shape: [K], unit: "1", description: "sub-sphere radii, unit size"}
  /material/density: {dtype: float64, shape: [1], unit: kg m-3, description: "solid density"}
