# Output of gt-graph: conformity of particle motions with the mean field by graph distance,
# and the persistence of force chains (paper "Movements at Distance and Force Chains").
schema: graintrace.graph
version: 1
description: >
  Definitions of libs/analysis/README.md (Graph). The contact graph of a snapshot has the
  particles as nodes and the particle pairs in contact as edges (normal forces of a pair's
  contacts summed); rattlers (fewer than rattler_min_contacts contacts, removed iteratively)
  are left out. /chi: for each chosen snapshot pair "<k>a" / "<k>b" (snapshot: the name of a,
  strain: eps11 of a), Eq. 10 chi^PQ over all pairs P < Q of the network at each hop
  distance A_PQ = /chi/distance (1..max_distance; Fig. 9: count, mean, population std, min,
  max; degenerate: pairs with du_ideal = 0, not counted), with the displacements and the cell
  strain increment E = H_b H_a^-1 - I from a to b. /force_chains (computed = 1 when done): at
  the reference snapshot the dominant chains, pairs P < Q at A_PQ = hop_distance whose
  harmonic-mean force f = A_PQ / F_PQ (hop_count) ranks in the top_fraction, as particle ids
  (reference_p, reference_q) with f descending; then for each later snapshot the Spearman
  rho of f over the union of the two dominant sets (Fig. 10), with elapsed_strain = s_later -
  s_reference in s = -eps11.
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
      reference_strain: {type: float64}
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
