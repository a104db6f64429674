# A simulation state: everything needed to continue a simulation, contact history included.
schema: graintrace.state
version: 2
extends: [graintrace.particles]
description: >
  The particle layout of particles.yaml plus the cell's motion and the contact history. /cell/velocity_gradient is L (H' = L H, rows i, columns j:
  L[i][j] = d v_i / d x_j); /cell/reference_edges is the box at the start of the current
  loading, so log strains are eps_ii = ln(H_ii / H0_ii). /contacts holds one row per active
  contact, identified by particle ids (first < second) and sub-sphere indices within each
  particle's shape; `image` is the periodic image n (integers) such that the branch vector is
  x_second + H n - x_first (particle centres; for clusters the two sub-spheres' centres follow from
  their particles' positions and orientations, same image); normal and overlap are those of the last evaluation, tangential_force
  the model's elastic tangential force on the second particle, and /contacts/history each
  contact's history record exactly as the kernel holds it (so a continued run reproduces the
  bits of an uninterrupted one), laid out as /contact_law/history_field lists (names, units,
  widths in doubles; history_odd 1: the field changes sign with the pair's order; fields are
  signed for first < second). `sliding` is 1 when the contact is at the Coulomb limit.
  /contact_law records the law the state was made with: attribute `model` (a registry name)
  and every parameter of that model and of the damping terms by name (parameter, value, SI);
  a later stage inherits it and refuses a different one unless told (contact_override). /simulation records step, time, the stage that wrote the state and the
  contact model in force. /compaction (written by gt-compact only) records how the state was
  made: attributes target_void_ratio (0: none), compaction_friction (the friction the packing
  reached its void ratio under; the law's friction when no target was set or the packing met it
  there), and the void ratio and coordination numbers (with / without rattlers) it ended with.
dimensions:
  C: contacts
  W: doubles in one contact's history record (the model's)
  P: contact-law parameters
  F: history fields of the model
groups:
  /simulation:
    attributes:
      step: {type: int64}
      time: {type: float64}
      stage: {type: string}
      contact_model: {type: string}
  /contact_law:
    attributes:
      model: {type: string}
datasets:
  /cell/velocity_gradient: {dtype: float64, shape: [3, 3], unit: s-1, description: "L, row-major"}
  /cell/reference_edges: {dtype: float64, shape: [3, 3], unit: m, description: "box edges (rows) at the start of loading"}
  /contacts/particle_id: {dtype: int64, shape: [C, 2], unit: "", description: "ids of the two particles, first < second"}
  /contacts/sub_sphere: {dtype: int32, shape: [C, 2], unit: "", description: "sub-sphere index within each particle's shape (0 for spheres); a contact is between two sub-spheres of different particles, each with its own history"}
  /contacts/image: {dtype: int32, shape: [C, 3], unit: "", description: "periodic image n of the second particle"}
  /contacts/normal: {dtype: float64, shape: [C, 3], unit: "1", description: "unit normal, first to second, as last evaluated"}
  /contacts/overlap: {dtype: float64, shape: [C], unit: m, description: "overlap at the last evaluation"}
  /contacts/normal_force: {dtype: float64, shape: [C], unit: N, description: "elastic normal force at the last evaluation"}
  /contacts/tangential_force: {dtype: float64, shape: [C, 3], unit: N, description: "stored elastic tangential force on the second particle (the model's history)"}
  /contacts/sliding: {dtype: uint8, shape: [C], unit: "", description: "1 at the Coulomb limit"}
  /contacts/history: {dtype: float64, shape: [C, W], unit: "", description: "the model's history record per contact (units per field: /contact_law/history_unit)"}
  /contact_law/parameter: {dtype: string, shape: [P], unit: "", description: "parameter names"}
  /contact_law/value: {dtype: float64, shape: [P], unit: "", description: "parameter values, SI (units as the program's --help lists them)"}
  /contact_law/history_field: {dtype: string, shape: [F], unit: "", description: "history field names, in record order"}
  /contact_law/history_unit: {dtype: string, shape: [F], unit: "", description: "history field units"}
  /contact_law/history_width: {dtype: int32, shape: [F], unit: "", description: "doubles per field"}
  /contact_law/history_odd: {dtype: int32, shape: [F], unit: "", description: "1: the field changes sign when the pair's order is exchanged"}
