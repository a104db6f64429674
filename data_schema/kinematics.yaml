# Output of gt-kinematics: contact motions over snapshot pairs, normalised by the mean-field
# tangential motion (paper "Grain Motions", Table 1 and Fig. 7).
schema: graintrace.kinematics
version: 2
description: >
  For each snapshot pair "<k>a" / "<k>b" of the triax input, every contact present in both
  is analysed with the definitions of libs/analysis/README.md (Kinematics): Eqs. 1, 2, 6-9
  (rolling convention in /pairs@rolling_convention), the xi1-xi2 frame of Fig. 2c and the
  temperate zone (latitude_min <= latitude <= latitude_max, degrees, when temperate_filter
  is 1). Increments come from the two stored states: the cell's strain increment
  E = H_b H_a^-1 - I stands for L dt, displacements are x_b - x_a through the periodic image,
  rotations the axis-angle of q_b q_a*. /motions names the M = 5 motions in order:
  centers_t (du_centers,t, Eq. 2), rigid_t (du_rigid,t, Eq. 1), roll (du_roll, Eq. 6),
  migration_p (t_p ds_p, Eq. 8) and measured_migration_p (t_p ds_p from the contact points).
  mean / standard_deviation [.., M, 2] are the mean and population std of each motion's xi1
  and xi2 components divided by |du_ideal,t|; vector_standard_deviation = sqrt(var xi1 +
  var xi2). Table 1 tabulates the xi1 std (README). xi1_counts / xi1_density are the xi1
  components / |du_ideal,t| on the bins /xi1_edges (Fig. 7b; density integrates to the
  fraction inside the edges). /pairs holds one row per pair (strain: eps11 of a and b);
  /scatter the normalised (xi1, xi2) of du_centers,t of the first contacts of each pair
  (Fig. 7a; at most max_scatter_points per pair), with the row of its pair. /small_strains
  and /large_strains merge the pairs whose midpoint -eps11 ((a + b) / 2) lies below / at or
  above /pairs@small_strain_limit (paper: 0.01 %), leaving out the pairs whose midpoint lies
  below /pairs@transient_strain (the start-up transient: /pairs/pooled 0).
  /tracks (optional, present only when the triax input has /tracks) follows each tracked
  contact of the input (same group names; paper Figs. 5 and 6). Index 0 of the [S, 2, ...]
  datasets is the first particle p, 1 the second q. direction is the unit body-frame point
  (body_point / |body_point|), latitude = asin(direction_z) and longitude =
  atan2(direction_y, direction_x) in degrees; path_length is the unfolded length sum |delta
  body_point| on each particle up to each sample, normalized_path_length the same over the
  particle's radius; elapsed_strain is strain - strain[0] (-eps11). Segment s runs from
  sample s-1 to s (entries of sample 0 are zero): sliding is the input's sliding flag at s
  (1: slip segment), du_rigid is Eq. 1 with the stored displacement and rotation
  increments and the mid-segment contact geometry, du_slip its tangential part (Eq. 5),
  du_roll Eq. 6 (rolling convention /pairs@rolling_convention). @mean_direction is the unit
  sum over segments of du_roll + du_slip / 2 (the trace on p, Eq. 8), zero when that sum is
  zero; roll_along and slip_along are du_roll and du_slip projected on it, cumulative_* their
  running sums.
dimensions:
  K: snapshot pairs
  M: motions (5)
  H: xi1 histogram bins
  H1: xi1 histogram edges (H + 1)
  N: scatter points
  S*: samples of a contact track
groups:
  /pairs:
    attributes:
      count: {type: int64}
      small_strain_limit: {type: float64}
      transient_strain: {type: float64}
      latitude_min: {type: float64}
      latitude_max: {type: float64}
      temperate_filter: {type: int64}
      rolling_convention: {type: string}
  /small_strains:
    attributes: &group
      pairs: {type: int64}
      accepted: {type: int64}
      outside_zone: {type: int64}
      degenerate: {type: int64}
  /large_strains:
    attributes: *group
  /tracks:
    required: false
    attributes:
      count: {type: int64}
  /tracks/*:
    required: false
    attributes:
      particle_id: {type: int64, shape: [2]}
      radius: {type: float64, shape: [2]}
      created_strain: {type: float64}
      ended_strain: {type: float64}
      censored: {type: int64}
      mean_direction: {type: float64, shape: [3]}
datasets:
  /motions: {dtype: string, shape: [M], unit: ""}
  /xi1_edges: {dtype: float64, shape: [H1], unit: "1"}
  /pairs/key: {dtype: string, shape: [K], unit: ""}
  /pairs/snapshot_a: {dtype: string, shape: [K], unit: ""}
  /pairs/snapshot_b: {dtype: string, shape: [K], unit: ""}
  /pairs/strain: {dtype: float64, shape: [K, 2], unit: "1", description: "eps11 of a and b"}
  /pairs/step: {dtype: int64, shape: [K, 2], unit: ""}
  /pairs/small_strain: {dtype: uint8, shape: [K], unit: "", description: "1: in the small-strain group"}
  /pairs/pooled: {dtype: uint8, shape: [K], unit: "", description: "1: merged into its group; 0: inside the start-up transient"}
  /pairs/contacts: {dtype: int64, shape: [K], unit: "", description: "contacts of a present in b"}
  /pairs/unmatched: {dtype: int64, shape: [K], unit: "", description: "contacts of a absent from b"}
  /pairs/accepted: {dtype: int64, shape: [K], unit: "", description: "contacts in the statistics"}
  /pairs/outside_zone: {dtype: int64, shape: [K], unit: ""}
  /pairs/degenerate: {dtype: int64, shape: [K], unit: "", description: "no xi frame (du_ideal,t = 0)"}
  /pairs/mean: {dtype: float64, shape: [K, M, 2], unit: "1", nonfinite: true}
  /pairs/standard_deviation: {dtype: float64, shape: [K, M, 2], unit: "1", nonfinite: true}
  /pairs/vector_standard_deviation: {dtype: float64, shape: [K, M], unit: "1", nonfinite: true}
  /pairs/xi1_counts: {dtype: float64, shape: [K, M, H], unit: "1"}
  /pairs/xi1_density: {dtype: float64, shape: [K, M, H], unit: "1", nonfinite: true}
  /scatter/pair: {dtype: int64, shape: [N], unit: "", description: "row in /pairs"}
  /scatter/xi: {dtype: float64, shape: [N, 2], unit: "1"}
  /small_strains/mean: {dtype: float64, shape: [M, 2], unit: "1", nonfinite: true}
  /small_strains/standard_deviation: {dtype: float64, shape: [M, 2], unit: "1", nonfinite: true}
  /small_strains/vector_standard_deviation: {dtype: float64, shape: [M], unit: "1", nonfinite: true}
  /small_strains/xi1_counts: {dtype: float64, shape: [M, H], unit: "1"}
  /small_strains/xi1_density: {dtype: float64, shape: [M, H], unit: "1", nonfinite: true}
  /large_strains/mean: {dtype: float64, shape: [M, 2], unit: "1", nonfinite: true}
  /large_strains/standard_deviation: {dtype: float64, shape: [M, 2], unit: "1", nonfinite: true}
  /large_strains/vector_standard_deviation: {dtype: float64, shape: [M], unit: "1", nonfinite: true}
  /large_strains/xi1_counts: {dtype: float64, shape: [M, H], unit: "1"}
  /large_strains/xi1_density: {dtype: float64, shape: [M, H], unit: "1", nonfinite: true}
  /tracks/*/strain: {dtype: float64, shape: [S*], unit: "1", description: "-eps11"}
  /tracks/*/elapsed_strain: {dtype: float64, shape: [S*], unit: "1"}
  /tracks/*/direction: {dtype: float64, shape: [S*, 2, 3], unit: "1", description: "unit body-frame contact point"}
  /tracks/*/latitude: {dtype: float64, shape: [S*, 2], unit: deg}
  /tracks/*/longitude: {dtype: float64, shape: [S*, 2], unit: deg}
  /tracks/*/path_length: {dtype: float64, shape: [S*, 2], unit: m, description: "unfolded, cumulative"}
  /tracks/*/normalized_path_length: {dtype: float64, shape: [S*, 2], unit: "1", description: "path_length / radius", nonfinite: true}
  /tracks/*/contact_radius: {dtype: float64, shape: [S*], unit: m}
  /tracks/*/sliding: {dtype: uint8, shape: [S*], unit: "", description: "1: segment ending at the sample slips"}
  /tracks/*/du_rigid: {dtype: float64, shape: [S*, 3], unit: m, description: "Eq. 1 per segment"}
  /tracks/*/du_slip: {dtype: float64, shape: [S*, 3], unit: m, description: "tangential du_rigid per segment"}
  /tracks/*/du_roll: {dtype: float64, shape: [S*, 3], unit: m, description: "Eq. 6 per segment"}
  /tracks/*/roll_along: {dtype: float64, shape: [S*], unit: m}
  /tracks/*/slip_along: {dtype: float64, shape: [S*], unit: m}
  /tracks/*/cumulative_roll_along: {dtype: float64, shape: [S*], unit: m}
  /tracks/*/cumulative_slip_along: {dtype: float64, shape: [S*], unit: m}
