// State files to and from the kernel's System: a packing or state file becomes a System (with
// its contact history when the file has one), and a System is written back as a state
// (data_schema/state.yaml) that another stage can continue from.
#pragma once
#include <graintrace/dem/system.hpp>
#include <graintrace/io/h5.hpp>
#include <graintrace/io/particles.hpp>

#include <optional>
#include <string>

namespace graintrace::stages {

/// A scene read from a file.
struct Scene {
  dem::System system;                 ///< particles, cell, shapes, contacts (history not yet seeded)
  std::vector<dem::ContactRecord> contacts;  ///< contacts with their history from a state file (empty for a packing)
  std::optional<contact::ContactLaw> law;    ///< the contact law a state file was made with (none for a packing)
  geom::Mat3 reference_lattice;       ///< H at the start of the current loading (strain reference)
  std::string kind;                   ///< schema of the file it came from
};

/// Reads a packing, state or triax file (validated against its schema). The caller sets the
/// contact law (stages::apply_contact_law), then seeds the contacts with
/// dem::restore_contacts(system, contacts) before the Simulation starts.
[[nodiscard]] Scene read_scene(const std::string& path);

/// Writes the state layout of `system` under `root` (particles in id order, contacts in id
/// order, cell, /simulation with `stage`).
void write_state(const io::Group& root, const dem::System& system, const geom::Mat3& reference_lattice,
                 const std::string& stage);

/// Writes /contact_law: the model, every parameter by name and the model's history layout.
void write_contact_law(const io::Group& root, const dem::System& system);

/// The System as files hold it: particles in id order with positions wrapped into the cell,
/// and the touching contacts in id order with their periodic images taken between the
/// wrapped positions (the kernel lets positions leave the cell between neighbour rebuilds).
struct FileView {
  io::ParticleData particles;
  std::vector<dem::ContactRecord> contacts;
};
[[nodiscard]] FileView file_view(const dem::System& system);

/// Row-major copy of a 3x3 matrix.
[[nodiscard]] std::vector<double> row_major(const geom::Mat3& m);

}  // namespace graintrace::stages
