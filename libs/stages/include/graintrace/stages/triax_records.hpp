// What gt-triax records while loading (data_schema/triax.yaml): the diagnostics series, the
// contact journal (an observer of the kernel's contact events) and the snapshots at listed
// strains. Records are kept in memory, written into the output at the end and into every
// checkpoint, and read back from a checkpoint on resume.
#pragma once
#include <graintrace/dem/diagnostics.hpp>
#include <graintrace/dem/events.hpp>
#include <graintrace/io/h5.hpp>
#include <graintrace/stages/state_io.hpp>

#include <map>
#include <tuple>
#include <string>
#include <unordered_map>
#include <vector>

namespace graintrace::stages {

/// Log strains eps_ii = ln(H_ii / H0_ii) of the cell against the reference lattice.
[[nodiscard]] geom::Vec3 log_strain(const geom::PeriodicCell& cell, const geom::Mat3& reference_lattice);

/// Diagnostics every `interval` steps, column by column as the file holds them.
class Series {
 public:
  /// `complete` false: the rows come from an engine that books less than ours (gt-lammps), so
  /// elastic energy, friction work and the unbalanced-force ratio may be NaN (the triax schema
  /// allows NaN there for this reason); every other quantity must still be finite.
  explicit Series(std::int64_t interval = 1, bool complete = true) : interval_(interval), complete_(complete) {}
  /// One row; `servo_work` is the lateral servo's cumulative pressure-error work (J, 0 without one).
  void add(const dem::Diagnostics& d, const geom::Vec3& strain, double servo_work = 0.0);
  void write(const io::Group& root) const;
  void read(const io::Group& root);
  [[nodiscard]] std::size_t size() const { return step_.size(); }
  [[nodiscard]] std::int64_t interval() const { return interval_; }

 private:
  std::int64_t interval_;
  bool complete_;
  std::vector<std::int64_t> step_, contact_count_;
  std::vector<double> time_, strain_, stress_, pressure_, deviator_, void_ratio_, coordination_, coordination_nr_,
      kinetic_, elastic_, boundary_work_, friction_work_, damping_work_, rescale_work_, energy_error_, unbalanced_, inertial_,
      sliding_, servo_work_;
};

/// The contact journal: every creation, extinction and strong/weak crossing with the strain,
/// both particles and each particle's contact count just after the event.
///
/// Strong state: for spheres that of each contact (normal force above strong_force_ratio x
/// the mean over contacts, the kernel's crossings). For sphere clusters it is the particle
/// pair's, as the paper's: the pair's total normal force over its member contacts above
/// strong_force_ratio x the mean pair total, judged at each check; its crossings name the
/// pair with sub_sphere (-1, -1), a strong pair whose last contact parts crosses to weak just
/// before that contact's extinction row, and /journal/initial/strong flags every member
/// contact of a strong pair.
class Journal final : public dem::ContactObserver {
 public:
  /// Starts from the contacts touching now (written to /journal/initial). Strong/weak
  /// crossings are recorded when they hold at a check, every `strong_check_interval` steps
  /// (1: every step; flickers shorter than the interval are then not recorded; 0: the engine
  /// reports none, as LAMMPS's fix pair/tracker, and the journal writes none, not even when
  /// a contact strong at the start breaks).
  Journal(const dem::System& system, const geom::Mat3& reference_lattice, double strong_force_ratio,
          std::int64_t strong_check_interval);
  void on_events(std::span<const dem::ContactEvent> events, double strong_threshold) override;
  /// The events of one step at axial log strain `strain` (on_events takes it from the cell).
  void record(std::span<const dem::ContactEvent> events, double strain, double strong_threshold);
  /// Writes the strong/weak crossings that hold now; call every strong_check_interval steps.
  void check();
  void write(const io::Group& root) const;
  /// Restores rows and counts from a checkpoint's /journal (taken right after a check).
  void read(const io::Group& root);
  [[nodiscard]] std::size_t size() const { return step_.size(); }

 private:
  const dem::System& system_;
  geom::Mat3 reference_lattice_;
  /// A contact: particle ids (first < second) and their members' indices (0 for spheres).
  using Key = std::tuple<std::int64_t, std::int64_t, std::int32_t, std::int32_t>;
  void append(std::int64_t step, double strain, std::uint8_t kind, const Key& key, double force, double threshold);
  /// Key of the particle pair a contact belongs to (clusters' strong state).
  [[nodiscard]] static Key pair_of(const Key& contact) { return {std::get<0>(contact), std::get<1>(contact), -1, -1}; }
  /// Clusters: the total normal force of each touching particle pair now, N.
  [[nodiscard]] std::map<Key, double> pair_totals() const;
  std::int64_t check_interval_;
  double strong_force_ratio_;
  bool by_pair_;                                      ///< sphere clusters: strong state of the particle pair
  std::map<Key, std::int32_t> pair_contacts_;         ///< clusters: touching member contacts of each pair
  /// Clusters: the strong threshold of the pairs strong at the start (from the input state,
  /// which a resumed run is built on too, so read() restores it as the first run had it).
  double initial_pair_threshold_ = 0;
  std::unordered_map<std::int64_t, std::int32_t> contacts_of_;  ///< id -> touching contacts now
  struct Strength {
    bool now = false;       ///< strong at the latest event
    bool recorded = false;  ///< strong as last written to the journal
    double force = 0;       ///< normal force at the latest event, N
    double threshold = 0;   ///< strong threshold then, N
  };
  std::map<Key, Strength> strength_;  ///< strong contacts and contacts crossed since the last check
  std::vector<std::int64_t> step_, particle_id_;
  std::vector<std::int32_t> sub_sphere_, initial_sub_;
  std::vector<std::uint8_t> kind_;
  std::vector<double> strain_, normal_force_, mean_normal_force_;
  std::vector<std::int32_t> contact_count_;
  std::vector<std::int64_t> initial_id_;
  std::vector<double> initial_force_;
  std::vector<std::uint8_t> initial_strong_;
};

/// A bag of named arrays with shapes, written to or read from one HDF5 group as is.
struct ArrayGroup {
  struct Array {
    io::Dtype dtype;
    io::Shape shape;
    std::string unit;
    std::vector<double> reals;          ///< float64 data
    std::vector<std::int64_t> integers; ///< int64, int32 and uint8 data, widened
  };
  std::vector<std::pair<std::string, Array>> arrays;
  std::vector<std::pair<std::string, double>> real_attributes;
  std::vector<std::pair<std::string, std::int64_t>> integer_attributes;
  void add(const std::string& name, std::vector<double> data, io::Shape shape, const std::string& unit);
  void add(const std::string& name, io::Dtype dtype, std::vector<std::int64_t> data, io::Shape shape, const std::string& unit);
  void write(const io::Group& group) const;
  [[nodiscard]] static ArrayGroup read(const io::Group& group);
};

/// Snapshots taken so far (each a group /snapshots/<name>, layout in triax.yaml).
class Snapshots {
 public:
  /// Records the system now under `name` at axial strain `strain` (eps11).
  void take(const std::string& name, const dem::System& system, double strain);
  void write(const io::Group& root) const;
  void read(const io::Group& root);
  [[nodiscard]] std::size_t size() const { return taken_.size(); }

 private:
  std::vector<std::pair<std::string, ArrayGroup>> taken_;
};

}  // namespace graintrace::stages
