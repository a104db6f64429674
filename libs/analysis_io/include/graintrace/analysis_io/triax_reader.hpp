// Reading a triax file (data_schema/triax.yaml) into the inputs of the analysis algorithms:
// the contact journal as a stream of JournalEvent chunks, the snapshots and their "<k>a" /
// "<k>b" pairs, per-contact ContactStep inputs for a pair (contacts matched by particle and
// sub-sphere ids, positions followed through the periodic image), particle displacements
// and the cell's strain increment over a pair, and contact graphs of a snapshot.
// The file must already have been opened with io::open_checked(path, {"graintrace.triax"}).
//
// Increments over a pair are taken from the stored states, not from velocities: the strain
// increment is E = H_b H_a⁻¹ − I (exact for the cell, whatever L did in between), a
// particle's displacement is x_b − x_a with x_b brought back through the periodic image
// nearest in fractional coordinates, and its rotation increment is the axis-angle of
// q_b q_a*. ContactStep is filled with velocity_gradient = E and dt = 1.
#pragma once
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <unordered_map>
#include <string_view>
#include <vector>

#include "graintrace/analysis/graph.hpp"
#include "graintrace/analysis/journal.hpp"
#include "graintrace/analysis/kinematics.hpp"
#include "graintrace/io/h5.hpp"

namespace graintrace::analysis_io {

using analysis::Mat3;
using analysis::Vec3;

/// Name and attributes of one snapshot group.
struct SnapshotInfo {
  std::string name;         ///< group name under /snapshots
  double strain = 0.0;      ///< ε11 at the snapshot (negative in compression)
  std::int64_t step = 0;    ///< simulation step
  double time = 0.0;        ///< simulation time, s
};

/// Two snapshots "<k>a" and "<k>b" a small strain step apart.
struct SnapshotPair {
  std::string key;          ///< the common prefix <k>
  SnapshotInfo a;           ///< the earlier state
  SnapshotInfo b;           ///< the later state
};

/// One contact of a snapshot, as stored.
struct SnapshotContact {
  std::array<std::int64_t, 2> particle_id{};  ///< ids, first < second
  std::array<std::int32_t, 2> sub_sphere{};   ///< sub-sphere index within each shape
  std::array<std::int32_t, 3> image{};        ///< n: branch = x_second + H n − x_first
  Vec3 normal = Vec3::UnitX();                ///< unit normal, first to second
  Vec3 point = Vec3::Zero();                  ///< contact point (any periodic image), m
  double normal_force = 0.0;                  ///< N
};

/// One snapshot read whole.
struct Snapshot {
  SnapshotInfo info;                          ///< name and attributes
  Mat3 cell = Mat3::Identity();               ///< H, lattice vectors as columns, m
  Mat3 velocity_gradient = Mat3::Zero();      ///< L, 1/s
  std::vector<std::int64_t> id;               ///< particle ids by row
  std::vector<double> radius;                 ///< m
  std::vector<Vec3> position;                 ///< m, wrapped into the cell
  std::vector<Eigen::Quaterniond> orientation;  ///< body to world
  std::vector<SnapshotContact> contacts;      ///< contacts by row
  std::unordered_map<std::int64_t, std::uint32_t> row_of_id;  ///< id -> row
  /// Row of a particle id; bad_input naming the snapshot when absent.
  [[nodiscard]] std::uint32_t row(std::int64_t particle_id) const;
  /// Branch vector x_second + H n − x_first of contact k, m.
  [[nodiscard]] Vec3 branch(const SnapshotContact& contact) const;
};

/// Whether the loading stage recorded `record` (journal, strong_crossings, tracks, snapshots)
/// into `file`: its attribute /records names it, or the file predates that attribute.
[[nodiscard]] bool has_record(const io::File& file, std::string_view record);
/// bad_input naming the file and /records when `record` was not recorded; `reader` is the
/// stage that needs it.
void require_record(const io::File& file, std::string_view record, std::string_view reader);

/// Every snapshot of the file, by step (then name).
[[nodiscard]] std::vector<SnapshotInfo> list_snapshots(const io::File& file);
/// The "<k>a" / "<k>b" pairs among them, by the step of a.
[[nodiscard]] std::vector<SnapshotPair> snapshot_pairs(std::span<const SnapshotInfo> snapshots);
/// Reads /snapshots/<name>.
[[nodiscard]] Snapshot read_snapshot(const io::File& file, const std::string& name);

/// ε11 of the final state: ln(H11 / H0_11) from /particles/all/box/edges and /cell/reference_edges.
[[nodiscard]] double final_strain(const io::File& file);
/// The surfaces of a file's particles at their contacts: a contact touches member sphere
/// `sub` of a particle, whose radius is the particle's size times the shape's unit member
/// radius (/shapes/sphere_radius). For a sphere that is the particle's radius; for a
/// sphere cluster it is the touching member's, the radius of curvature the rolling of
/// Eq. 6 needs (K = (I − n⊗n)/R_member). Read from /particles/all/{id, species} and /shapes.
class MemberRadii {
 public:
  [[nodiscard]] static MemberRadii read(const io::File& file);
  /// Unit radius of member `sub` of particle `id`; bad_input naming the dataset when the id or
  /// the member is not in the file.
  [[nodiscard]] double unit(std::int64_t id, std::int32_t sub) const;
  /// True when every particle is a plain sphere (one member of unit radius at its centre).
  [[nodiscard]] bool spheres_only() const { return spheres_only_; }

 private:
  std::string file_;
  std::unordered_map<std::int64_t, std::int32_t> species_;
  std::vector<std::int64_t> offset_;
  std::vector<double> radius_;
  bool spheres_only_ = true;
};

/// Contacts at the start of loading (/journal/initial) as `created` records, counts per
/// particle taken from the list itself, plus `became_strong` records for the strong ones
/// (`by_pair`: one per strong particle pair, whose member contacts all carry the flag).
[[nodiscard]] std::vector<analysis::JournalEvent> read_initial_contacts(const io::File& file, double start_strain,
                                                                        bool by_pair = false);
/// Streams /journal in blocks of `chunk_rows` rows to `consume`; returns the events read.
std::size_t read_journal(const io::File& file, std::size_t chunk_rows,
                         const std::function<void(std::span<const analysis::JournalEvent>)>& consume);

/// E = H_b H_a⁻¹ − I, the strain increment of the cell over the pair.
[[nodiscard]] Mat3 strain_increment(const Snapshot& a, const Snapshot& b);
/// Total displacement of each particle (rows of a) from a to b through the periodic image, m.
[[nodiscard]] std::vector<Vec3> displacements(const Snapshot& a, const Snapshot& b);
/// Rotation increment (axis × angle) of each particle (rows of a) from a to b, rad.
[[nodiscard]] std::vector<Vec3> rotation_increments(const Snapshot& a, const Snapshot& b);

/// ContactStep inputs for the contacts present in both snapshots.
struct PairSteps {
  std::vector<analysis::ContactStep> steps;   ///< one per matched contact, in a's order
  std::vector<std::size_t> contact_row;       ///< row in a.contacts of each step
  std::size_t unmatched = 0;                  ///< contacts of a absent from b
};
/// Builds the steps of every contact of a that b still has (same ids and sub-spheres). The
/// centres are the particles' (for a cluster, its centre of mass: Eqs. 1, 2 and 9 with r_p,
/// r_q from the particle centres to the contact point); each step's radii are those of the
/// touching members (`members`), so Eq. 6 uses the surface's curvature at the contact.
[[nodiscard]] PairSteps pair_contact_steps(const Snapshot& a, const Snapshot& b, const MemberRadii& members,
                                           analysis::RollingConvention rolling = analysis::RollingConvention::geometric);

/// Contact graph of a snapshot with node k = particle node_ids[k]; contacts of particles not
/// in node_ids are an error. Forces and branch vectors as stored.
[[nodiscard]] analysis::ContactGraph snapshot_graph(const Snapshot& snapshot, std::span<const std::int64_t> node_ids);

}  // namespace graintrace::analysis_io
