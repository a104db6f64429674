// The simulation kernel: advances a System by velocity Verlet in the deforming periodic cell.
// One step: (1) the cell controller, if any, sets L from the last stress; (2) half kick and
// drift x += dt (v' + L x), H += dt L H; (3) neighbour rebuild when the largest displacement
// since the last build, including the cell's own deformation, could close the skin; (4) the
// force loop, once per pair, templated on the contact model; (5) deterministic per-body gather
// and the second half kick. Threads never change the bits: reductions run over fixed chunks.
#pragma once
#include <graintrace/dem/events.hpp>
#include <graintrace/dem/servo.hpp>
#include <graintrace/dem/system.hpp>
#include <graintrace/dem/thread_governor.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace graintrace::dem {

namespace detail {
struct PairChunk;
struct BodyChunk;
struct PairConstants;
struct SecondTerms;
struct CheckpointAccess;  ///< capture / restore (checkpoint.hpp)
}  // namespace detail

struct SimulationOptions {
  double time_step = 0.0;             ///< dt, s; 0: safety_factor x the model's critical step
  double safety_factor = 0.3;         ///< dt / critical step when time_step is 0, 1
  bool force_time_step = false;       ///< accept a time_step above the critical step
  double skin = 0.2;                  ///< Verlet skin, as a fraction of the mean radius, 1
  double local_damping = 0.0;         ///< Cundall local damping coefficient alpha (0: off), 1
  int threads = 0;                    ///< OpenMP threads; 0: the OpenMP default
  /// With several threads: step on all of them or on one, whichever is faster now, timed while
  /// the run goes on (thread_governor.hpp; the bits are the same). false: always all of them.
  bool adapt_threads = true;
  ThreadGovernorSettings thread_governor;  ///< its trial and run lengths
  int reorder_interval = 20;          ///< neighbour rebuilds between spatial reorderings (0: never)
  double max_overlap_ratio = 0.05;    ///< blow-up: overlap / smaller radius above this, 1
  double runaway_energy_factor = 10.0;///< blow-up: kinetic energy above this x (initial energy + boundary work), 1
  int check_interval = 100;           ///< steps between NaN / runaway scans
  double strong_force_ratio = 1.0;    ///< events: strong when f_n > ratio x the mean normal force, 1
  bool vector_kernel = true;          ///< several contacts per SIMD step where the model allows it (same bits)
  /// Skip the work a scene does not need, with the same bits (tests/dem/test_lean.cpp): at
  /// friction 0 the model's normal law alone and no tangential history (frictionless.hpp);
  /// damping terms whose ratios are 0 are not evaluated. false: the full path, for the tests
  /// that compare the two and for measuring what the lean path saves.
  bool lean = true;
  /// Events: report strong/weak crossings (false: creations and breaks only, as a journal that
  /// records no crossings needs).
  bool strong_events = true;
};

/// Wall-clock split of the kernel's work, s (printed at the end of long stages).
struct KernelTiming {
  double integrate = 0.0;  ///< kicks, drift, controller
  double neighbour = 0.0;  ///< wrap, reorder, bins, pair list, history merge
  double force = 0.0;      ///< contact force loop
  double gather = 0.0;     ///< per-body gather and second kick
};

class Simulation {
 public:
  /// Bind to `system` (kept by reference; it must outlive the Simulation). Chooses the model
  /// from system.model (bad_input if unknown) and the time step (see SimulationOptions).
  explicit Simulation(System& system, SimulationOptions options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advance `count` steps. Throws numerical_failure (exit code 3) naming the step and the
  /// particle on NaN, overlap beyond max_overlap_ratio or runaway kinetic energy.
  void step(std::int64_t count = 1);

  /// Wrap positions into the cell and rebuild the neighbour list now (history kept), then
  /// re-evaluate forces without advancing; call before writing positions to a file.
  void rebuild();
  /// Re-evaluate forces at the current state without advancing (after editing the System).
  void refresh();

  /// dt, s.
  [[nodiscard]] double time_step() const { return dt_; }
  /// The model's stable limit for this scene (smallest particle, largest overlap), s.
  [[nodiscard]] double critical_time_step() const;
  /// Set dt (s); throws bad_input above the critical step unless `force`.
  void set_time_step(double dt, bool force = false);

  /// Cell controller consulted every step (non-owning; nullptr: L stays as set on the cell).
  void set_controller(CellController* controller) { controller_ = controller; }
  /// Contact event observer (non-owning; nullptr: events off, no cost).
  void set_observer(ContactObserver* observer) { observer_ = observer; }

  /// Contact stress sum_c l (x) f / V at the last evaluation, compression-positive, Pa.
  [[nodiscard]] Mat3 contact_stress() const;
  /// Kinetic stress sum_b m v' (x) v' / V at the last step, Pa.
  [[nodiscard]] Mat3 kinetic_stress() const;
  /// contact_stress() + kinetic_stress(), Pa.
  [[nodiscard]] Mat3 stress() const { return contact_stress() + kinetic_stress(); }
  /// Affine (Voigt) estimate of the bulk stiffness, sum_c k_n |l|^2 / (9 V), Pa.
  [[nodiscard]] double bulk_stiffness() const { return stiffness_sum_ / (9.0 * sys_.cell.volume()); }
  /// Translational + rotational kinetic energy at the last step, J.
  [[nodiscard]] double kinetic_energy() const { return kinetic_energy_; }

  [[nodiscard]] const SimulationOptions& options() const { return options_; }
  [[nodiscard]] const KernelTiming& timing() const { return timing_; }
  [[nodiscard]] std::int64_t rebuild_count() const { return rebuild_count_; }
  /// Verlet skin, m.
  [[nodiscard]] double skin() const { return skin_; }
  /// Centre distance within which pairs are listed: 2 x largest (outer) radius + skin, m. The
  /// neighbour search needs every cell face width to be at least twice this.
  [[nodiscard]] double neighbour_cutoff() const { return 2.0 * (clusters_ ? max_outer_radius_ : max_radius_) + skin_; }
  /// Row index of the model in the registry.
  [[nodiscard]] std::size_t model_index() const { return model_index_; }
  /// Threads the simulation may use (the governor, when adapting, runs some steps on one).
  [[nodiscard]] int threads() const { return threads_; }
  /// The thread governor (adapt_threads with several threads), else null.
  [[nodiscard]] const ThreadGovernor* thread_governor() const { return governor_ ? &*governor_ : nullptr; }
  /// Contacts per force-loop step (1: scalar; 2: SSE2 pairs). Results do not depend on it.
  [[nodiscard]] int vector_width() const { return width_; }
  /// True when the scene holds non-sphere shapes (contacts between member spheres).
  [[nodiscard]] bool clusters() const { return clusters_; }
  /// Rows the contact store refers to: member spheres (bodies in a sphere-only scene).
  [[nodiscard]] std::size_t contact_rows() const {
    return clusters_ ? members_.size() : sys_.particles.size();
  }

 private:
  friend struct detail::CheckpointAccess;

  /// f(Model{}) with the kernel's model type: the law's row, or its frictionless form when the
  /// lean path applies (zeroing the contact histories when the scene turns frictionless).
  template <class F>
  void dispatch_kernel(F&& f);
  template <class Model, bool Events>
  void run(std::int64_t count);
  template <class Model, bool Events>
  void compute_forces(double increment_dt);
  template <class Model, bool Events, int W>
  void force_loop(double increment_dt);
  void ensure_started();
  void build_neighbours();
  void kick_drift(double dt);
  void gather_kick(double half_dt);
  /// Cluster scenes: the rigid-body kick and drift, and the gather over members to bodies.
  void kick_drift_clusters(double dt);
  void gather_kick_clusters(double half_dt);
  /// The gather's per-chunk sums (kinetic tensor and energy, damping work; clusters: the
  /// branch corrections of the contact stress), in chunk order.
  void reduce_gather_chunks(std::size_t chunks, bool branch_corrections);
  /// Cluster scenes: member arms, positions, velocities and spins from the bodies' state.
  void update_member_motion();
  void check_health(bool full_scan);
  void update_caches();
  /// Recompute every cache derived from the System (after restore from a KernelImage).
  void refresh_derived();
  /// Per-pair R*, m*, 1/min(r) for the current pair list and rows.
  void update_pair_constants();
  [[nodiscard]] bool needs_rebuild() const;

  System& sys_;
  SimulationOptions options_;
  std::size_t model_index_ = 0;
  double dt_ = 0.0;
  double skin_ = 0.0;
  int threads_ = 1;
  int active_threads_ = 1;            ///< threads of the step being run (threads_, or the governor's choice)
  std::optional<ThreadGovernor> governor_;
  int width_ = 1;                     ///< contacts per force-loop step (number pack width)
  double body_damping_ratio_ = 0.0;   ///< beta_b of the contact law
  bool started_ = false;
  bool frictionless_ = false;         ///< the last dispatch ran the frictionless form
  CellController* controller_ = nullptr;
  ContactObserver* observer_ = nullptr;
  KernelTiming timing_;
  std::int64_t rebuild_count_ = 0;

  // Caches, refreshed when the particle rows change.
  std::vector<double> inverse_mass_;
  std::vector<double> inverse_inertia_;
  double max_radius_ = 0.0;
  double min_radius_ = 0.0;
  double min_mass_ = 0.0;

  // Cluster scenes (clusters_): member spheres, rows contiguous per body (member_layout); the
  // force loop runs over them exactly as over spheres.
  bool clusters_ = false;
  MemberLayout members_;
  std::vector<Vec3> member_arm_;             ///< R(q) offset, m
  std::vector<Vec3> member_position_;        ///< x_b + arm, m
  std::vector<Vec3> member_velocity_;        ///< fluctuation about L x_member: v'_b + w x arm - L arm, m/s
  std::vector<Vec3> member_spin_;            ///< w_b, rad/s
  std::vector<std::int64_t> member_body_id_; ///< id of the member's body
  std::vector<Vec3> principal_moments_;      ///< per body, kg m^2
  std::vector<std::uint8_t> isotropic_;      ///< per body: equal principal moments
  std::vector<double> outer_radius_;         ///< per body: farthest member surface from the centre, m
  double max_outer_radius_ = 0.0;            ///< m

  // Neighbour bookkeeping.
  std::vector<Vec3> build_position_;  ///< positions at the last build, m
  Mat3 build_inverse_lattice_;        ///< H^-1 at the last build
  double max_drift2_ = 0.0;           ///< largest squared non-affine displacement since the build, m^2
  int rebuilds_since_reorder_ = 0;

  // Step results.
  Mat3 contact_sum_ = Mat3::Zero();   ///< sum_c l (x) f at the last evaluation, N m
  Mat3 kinetic_sum_ = Mat3::Zero();   ///< sum_b m v' (x) v' at the last step, J
  double kinetic_energy_ = 0.0;       ///< translational + rotational at the last step, J
  double max_overlap_ratio_ = 0.0;    ///< at the last evaluation
  std::int64_t max_overlap_pair_ = -1;
  double stiffness_sum_ = 0.0;        ///< sum_c k_n |l|^2 at the last evaluation, N m
  double mean_normal_force_ = 0.0;    ///< over touching contacts at the last evaluation, N
  double event_threshold_ = 0.0;      ///< strong threshold the last evaluation's events were judged against, N
  double step_friction_work_ = 0.0;
  double step_damping_work_ = 0.0;
  double step_rescale_work_ = 0.0;
  double step_local_damping_work_ = 0.0;
  double step_body_damping_work_ = 0.0;
  std::vector<double> body_damping_rate_;  ///< c_b / m_b per row from the last gather, 1/s
  /// One thread, spheres: the force loop adds each pair's force, torques and k_n to its two
  /// bodies as it goes (in pair order, the gather's order), so the gather pass has no sums to do.
  bool scattered_ = false;
  std::vector<double> body_stiffness_;  ///< sum of the bodies' contact k_n when scattered_, N/m

  /// The second-row terms in gather order (second_pairs' slots), written by the force loop
  /// beside the per-pair arrays: the gather then reads them in sequence (a listed pair's
  /// second row lies anywhere, and reading through the pair index waited on memory). Rebuilt
  /// from the contact store when invalid (a new pair list, restored rows, a scattered step).
  std::vector<std::int32_t> second_slot_;            ///< per listed pair: its slot in second_pairs
  std::vector<detail::SecondTerms> second_terms_;    ///< per slot
  bool second_terms_valid_ = false;
  void refresh_second_terms();

  std::vector<detail::PairConstants> pair_constants_;  ///< per listed pair, refreshed at each build
  std::vector<detail::PairChunk> pair_chunks_;  ///< per-chunk partial sums of the force loop
  std::vector<detail::BodyChunk> body_chunks_;  ///< per-chunk partial sums of the body loops
  std::vector<ContactEvent> events_;
  std::vector<Vec3> scratch_fractional_;
  std::vector<std::int32_t> scratch_bin_;
};

}  // namespace graintrace::dem
