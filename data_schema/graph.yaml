# Output of gt-graph: conformity of particle motions with the mean field by graph distance,
# and the persistence of force chains (paper "Movements at Distance and Force Chains").
schema: graintrace.graph
version: 2
description: >
  Definitions of libs/analysis/README.md (Graph). The contact graph of a snapshot has the
  particles as nodes and the particle pairs in contact as edges (normal forces of a pair's
  contacts summed); rattlers (fewer than rattler_min_contacts contacts, removed iteratively)
  are left out. Strains: `strain` datasets are the recorded eps11 of a snapshot (negative in
  compression, as in triax.h5); reference_strain and elapsed_strain are in s = -eps11
  (compression positive, as the paper plots and as journal.h5 /strong@reference_strain).
  /chi: for each chosen snapshot pair "<k>a" / "<k>b" (snapshot: the name of a,
  strain: eps11 of a), Eq. 10 chi^PQ over all pairs P < Q of the network at each hop
  distance A_PQ = /chi/distance (1..max_distance; Fig. 9: count, mean, population std, min,
  max; degenerate: pairs with du_ideal = 0, not counted), with the displacements and the cell
  strain increment E = H_b H_a^-1 - I from a to b. l^PQ is the branch-vector sum of a
  shortest network path; where the shortest paths reach several periodic images of Q
  (multiple_images counts those pairs) it is the shortest such sum: the image that is both
  A_PQ hops and nearest in space away (not the first breadth-first path's, which depends on
  the numbering; not the nearest image of Q, which may lie more than A_PQ hops away).
  cell_limited = 1 flags distances d with d x mean_branch_length > half_cell_width (half the
  smallest face-to-face width of the cell at a): there paths can wrap round the periodic
  cell and chi depends on the image convention, so read those columns with care (the paper:
  "greater distances would extend beyond the periodic boundaries"). /force_chains (computed = 1 when done): at
  the reference snapshot the dominant chains, pairs P < Q at A_PQ = hop_distance whose
  harmonic-mean force f = A_PQ / F_PQ (hop_count) ranks in the top_fraction, as particle ids
  (reference_p, reference_q) with f descending; then for each later snapshot the Spearman
  rho of f over the union of the two dominant sets (Fig. 10), with elapsed_strain = s_later -
  s_reference in s = -eps11.
history:
  1: first version
  2: /force_chains@reference_strain is s = -eps11 (was eps11); /chi gains multiple_images,
     cell_limited, mean_branch_length and half_cell_width; l^PQ is the nearest shortest-path
     image of Q (was the first breadth-first path's)
dimensions:
  G: snapshot pairs with chi
  D: hop distances (max_distance)
  C: dominant chains at the reference
  L: later snapshots compared with the reference
groups:
  /chi:
    attributes:
      max_distance: {type: int64}
      rattler_min_contacts: {type: int64}
  /force_chains:
    attributes:
      computed: {type: int64}
      reference: {type: string}
      reference_strain: {type: float64, description: "s = -eps11 of the reference snapshot"}
      hop_distance: {type: int64}
      top_fraction: {type: float64}
      hop_count: {type: string}
      rattler_min_contacts: {type: int64}
datasets:
  /chi/snapshot: {dtype: string, shape: [G], unit: "", description: "snapshot a of each pair"}
  /chi/strain: {dtype: float64, shape: [G], unit: "1", description: "eps11 of a"}
  /chi/distance: {dtype: int64, shape: [D], unit: "", description: "hop distance A_PQ"}
  /chi/particles: {dtype: int64, shape: [G], unit: "", description: "particles in the network (not rattlers)"}
  /chi/rattlers: {dtype: int64, shape: [G], unit: ""}
  /chi/count: {dtype: int64, shape: [G, D], unit: ""}
  /chi/degenerate: {dtype: int64, shape: [G, D], unit: ""}
  /chi/mean: {dtype: float64, shape: [G, D], unit: "1", nonfinite: true}
  /chi/standard_deviation: {dtype: float64, shape: [G, D], unit: "1", nonfinite: true}
  /chi/min: {dtype: float64, shape: [G, D], unit: "1", nonfinite: true}
  /chi/max: {dtype: float64, shape: [G, D], unit: "1", nonfinite: true}
  /chi/multiple_images: {dtype: int64, shape: [G, D], unit: "", description: "pairs whose shortest paths reach more than one image of Q"}
  /chi/cell_limited: {dtype: uint8, shape: [G, D], unit: "", description: "1: d x mean_branch_length > half_cell_width"}
  /chi/mean_branch_length: {dtype: float64, shape: [G], unit: m, description: "mean |branch| over the network's pairs at a"}
  /chi/half_cell_width: {dtype: float64, shape: [G], unit: m, description: "half the smallest face-to-face width of the cell at a"}
  /force_chains/reference_p: {dtype: int64, shape: [C], unit: "", description: "particle id P"}
  /force_chains/reference_q: {dtype: int64, shape: [C], unit: "", description: "particle id Q"}
  /force_chains/reference_intensity: {dtype: float64, shape: [C], unit: N, description: "A_PQ / F_PQ, descending"}
  /force_chains/snapshot: {dtype: string, shape: [L], unit: ""}
  /force_chains/strain: {dtype: float64, shape: [L], unit: "1", description: "eps11 of the later snapshot"}
  /force_chains/elapsed_strain: {dtype: float64, shape: [L], unit: "1", description: "s_later - s_reference"}
  /force_chains/rho: {dtype: float64, shape: [L], unit: "1", nonfinite: true}
  /force_chains/reference_chains: {dtype: int64, shape: [L], unit: ""}
  /force_chains/later_chains: {dtype: int64, shape: [L], unit: ""}
  /force_chains/shared_chains: {dtype: int64, shape: [L], unit: ""}
  /force_chains/union_size: {dtype: int64, shape: [L], unit: ""}
