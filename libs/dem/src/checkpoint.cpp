// Kernel images for bit-identical restart (see checkpoint.hpp). Every entry is listed once in
// CheckpointAccess::transfer, which both captures and restores, so the two directions cannot
// drift apart: adding a piece of state means adding one line there.
#include <graintrace/core/error.hpp>
#include <graintrace/dem/checkpoint.hpp>
#include "simulation_detail.hpp"

#include <string>
#include <type_traits>

namespace graintrace::dem {

namespace {

/// Copies between typed kernel state and the image's flat arrays, in one direction.
class Codec {
 public:
  Codec(KernelImage& image, bool writing) : image_(image), writing_(writing) {}

  // ---- reals -----------------------------------------------------------------------------
  void real(const std::string& name, double& value) {
    if (writing_) {
      image_.reals[name] = {value};
    } else {
      value = real_entry(name, 1)[0];
    }
  }
  void reals(const std::string& name, std::vector<double>& values, std::size_t rows) {
    if (writing_) {
      image_.reals[name] = values;
    } else {
      values = real_entry(name, rows);
    }
  }
  void vec3s(const std::string& name, std::vector<Vec3>& values, std::size_t rows) {
    if (writing_) {
      std::vector<double>& out = image_.reals[name];
      out.resize(3 * values.size());
      for (std::size_t k = 0; k < values.size(); ++k) {
        for (int a = 0; a < 3; ++a) out[3 * k + static_cast<std::size_t>(a)] = values[k][a];
      }
    } else {
      const std::vector<double>& in = real_entry(name, 3 * rows);
      values.resize(rows);
      for (std::size_t k = 0; k < rows; ++k) values[k] = Vec3(in[3 * k], in[3 * k + 1], in[3 * k + 2]);
    }
  }
  /// Quaternions as (w, x, y, z).
  void quats(const std::string& name, std::vector<Quat>& values, std::size_t rows) {
    if (writing_) {
      std::vector<double>& out = image_.reals[name];
      out.resize(4 * values.size());
      for (std::size_t k = 0; k < values.size(); ++k) {
        out[4 * k] = values[k].w();
        out[4 * k + 1] = values[k].x();
        out[4 * k + 2] = values[k].y();
        out[4 * k + 3] = values[k].z();
      }
    } else {
      const std::vector<double>& in = real_entry(name, 4 * rows);
      values.resize(rows);
      for (std::size_t k = 0; k < rows; ++k) values[k] = Quat(in[4 * k], in[4 * k + 1], in[4 * k + 2], in[4 * k + 3]);
    }
  }
  /// A 3x3 matrix, row-major.
  void mat3(const std::string& name, Mat3& value) {
    if (writing_) {
      std::vector<double>& out = image_.reals[name];
      out.resize(9);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) out[static_cast<std::size_t>(3 * i + j)] = value(i, j);
      }
    } else {
      const std::vector<double>& in = real_entry(name, 9);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) value(i, j) = in[static_cast<std::size_t>(3 * i + j)];
      }
    }
  }

  // ---- integers (any integral type or bool, widened to int64) ----------------------------
  template <class T>
  void integer(const std::string& name, T& value) {
    if (writing_) {
      image_.integers[name] = {static_cast<std::int64_t>(value)};
    } else {
      value = narrow<T>(name, integer_entry(name, 1)[0]);
    }
  }
  template <class T>
  void integers(const std::string& name, std::vector<T>& values, std::size_t rows) {
    if (writing_) {
      std::vector<std::int64_t>& out = image_.integers[name];
      out.resize(values.size());
      for (std::size_t k = 0; k < values.size(); ++k) out[k] = static_cast<std::int64_t>(values[k]);
    } else {
      const std::vector<std::int64_t>& in = integer_entry(name, rows);
      values.resize(rows);
      for (std::size_t k = 0; k < rows; ++k) values[k] = narrow<T>(name, in[k]);
    }
  }

  /// Length of an entry (reading only), for arrays whose length the image itself defines.
  [[nodiscard]] std::size_t length(const std::string& name, std::size_t per_row = 1) const {
    if (writing_) return 0;
    const auto r = image_.reals.find(name);
    const std::size_t size = r != image_.reals.end() ? r->second.size() : integers_entry(name).size();
    if (size % per_row != 0) {
      throw bad_input("kernel image: entry '" + name + "' has " + std::to_string(size) +
                      " values, not a multiple of " + std::to_string(per_row));
    }
    return size / per_row;
  }

  [[nodiscard]] bool writing() const { return writing_; }

 private:
  const std::vector<double>& real_entry(const std::string& name, std::size_t size) const {
    const auto it = image_.reals.find(name);
    if (it == image_.reals.end()) throw bad_input("kernel image: real entry '" + name + "' is missing");
    check_size(name, it->second.size(), size);
    return it->second;
  }
  const std::vector<std::int64_t>& integers_entry(const std::string& name) const {
    const auto it = image_.integers.find(name);
    if (it == image_.integers.end()) throw bad_input("kernel image: entry '" + name + "' is missing");
    return it->second;
  }
  const std::vector<std::int64_t>& integer_entry(const std::string& name, std::size_t size) const {
    const std::vector<std::int64_t>& v = integers_entry(name);
    check_size(name, v.size(), size);
    return v;
  }
  static void check_size(const std::string& name, std::size_t found, std::size_t expected) {
    if (found != expected) {
      throw bad_input("kernel image: entry '" + name + "' has " + std::to_string(found) + " values, expected " +
                      std::to_string(expected));
    }
  }
  template <class T>
  static T narrow(const std::string& name, std::int64_t value) {
    if constexpr (std::is_same_v<T, bool>) {
      if (value != 0 && value != 1) throw bad_input("kernel image: entry '" + name + "' is not a flag (0 or 1)");
      return value != 0;
    } else {
      const auto out = static_cast<T>(value);
      if (static_cast<std::int64_t>(out) != value) {
        throw bad_input("kernel image: entry '" + name + "' value " + std::to_string(value) + " is out of range");
      }
      return out;
    }
  }

  KernelImage& image_;
  bool writing_;
};

}  // namespace

namespace detail {

struct CheckpointAccess {
  /// Capture (codec writing) or restore (codec reading) every piece of state, one line each.
  static void transfer(Simulation& sim, Codec& io) {
    System& sys = sim.sys_;
    Particles& p = sys.particles;
    ContactStore& c = sys.contacts;

    std::int64_t version = k_kernel_image_version;
    io.integer("checkpoint/version", version);
    if (version != k_kernel_image_version) {
      throw bad_input("kernel image: version " + std::to_string(version) + ", this kernel reads version " +
                      std::to_string(k_kernel_image_version));
    }
    auto model = static_cast<std::int64_t>(sim.model_index_);
    io.integer("system/model_index", model);
    if (model != static_cast<std::int64_t>(sim.model_index_)) {
      throw bad_input("kernel image: contact model index " + std::to_string(model) + " differs from this run's '" +
                      sys.law.model + "' (index " + std::to_string(sim.model_index_) + ")");
    }
    auto count = static_cast<std::int64_t>(p.size());
    io.integer("particles/count", count);
    if (count != static_cast<std::int64_t>(p.size())) {
      throw bad_input("kernel image: " + std::to_string(count) + " particles, the system has " +
                      std::to_string(p.size()));
    }
    const std::size_t n = p.size();

    // System: particles in their current row order.
    io.integers("particles/id", p.id, n);
    io.integers("particles/species", p.species, n);
    io.reals("particles/radius", p.radius, n);
    io.reals("particles/mass", p.mass, n);
    io.reals("particles/inertia", p.inertia, n);
    io.vec3s("particles/position", p.position, n);
    io.vec3s("particles/velocity", p.velocity, n);
    io.vec3s("particles/angular_velocity", p.angular_velocity, n);
    io.quats("particles/orientation", p.orientation, n);
    io.vec3s("particles/force", p.force, n);
    io.vec3s("particles/torque", p.torque, n);

    // Cell: H and L (H^-1 and the volume are recomputed from H exactly as the kernel does).
    Mat3 lattice = sys.cell.lattice();
    Mat3 velocity_gradient = sys.cell.velocity_gradient();
    io.mat3("cell/lattice", lattice);
    io.mat3("cell/velocity_gradient", velocity_gradient);
    if (!io.writing()) {
      sys.cell.set_lattice(lattice);
      sys.cell.set_velocity_gradient(velocity_gradient);
    }

    // Contact store: pairs, history, last forces, flags and the gather index.
    const std::size_t pairs = io.writing() ? c.size() : io.length("contacts/first");
    io.integers("contacts/first", c.first, pairs);
    io.integers("contacts/second", c.second, pairs);
    io.integers("contacts/image", c.image, pairs);
    io.integers("contacts/flags", c.flags, pairs);
    if (!io.writing() && c.history_width() == 0 && pairs > 0) {
      throw bad_input("kernel image: the contact store has no history layout (set the contact law first)");
    }
    io.vec3s("contacts/normal", c.normal, pairs);
    io.reals("contacts/overlap", c.overlap, pairs);
    io.reals("contacts/history", c.history, pairs * c.history_width());
    io.reals("contacts/normal_stiffness", c.normal_stiffness, pairs);
    io.vec3s("contacts/force", c.force, pairs);
    io.vec3s("contacts/torque_first", c.torque_first, pairs);
    io.vec3s("contacts/torque_second", c.torque_second, pairs);
    io.reals("contacts/normal_force", c.normal_force, pairs);
    const std::size_t index_rows = io.writing() ? c.first_begin.size() : io.length("contacts/first_begin");
    const std::size_t rows = sim.contact_rows();  // bodies, or member spheres in a cluster scene
    if (index_rows != 0 && index_rows != rows + 1) {
      throw bad_input("kernel image: entry 'contacts/first_begin' has " + std::to_string(index_rows) +
                      " values, expected 0 or " + std::to_string(rows + 1));
    }
    io.integers("contacts/first_begin", c.first_begin, index_rows);
    io.integers("contacts/second_begin", c.second_begin, index_rows);
    io.integers("contacts/second_pairs", c.second_pairs, index_rows == 0 ? 0 : pairs);

    // Model parameters, clock and energy ledger.
    // Every parameter of the law, by name (the model itself is checked by the caller).
    for (auto& [name, value] : sys.law.values) io.real("law/" + name, value);
    io.real("system/density", sys.density);
    io.integer("system/step", sys.step);
    io.real("system/time", sys.time);
    EnergyLedger& e = sys.energy;
    io.integer("energy/started", e.started);
    io.real("energy/initial_energy", e.initial_energy);
    io.real("energy/boundary_work", e.boundary_work);
    io.real("energy/friction_work", e.friction_work);
    io.real("energy/damping_work", e.damping_work);
    io.real("energy/local_damping_work", e.local_damping_work);
    io.real("energy/body_damping_work", e.body_damping_work);
    io.real("energy/rescale_work", e.rescale_work);

    // Simulation: time step, neighbour-build reference, counters, last-evaluation results.
    io.real("simulation/time_step", sim.dt_);
    io.real("simulation/skin", sim.skin_);
    io.integer("simulation/started", sim.started_);
    io.integer("simulation/rebuild_count", sim.rebuild_count_);
    io.integer("simulation/rebuilds_since_reorder", sim.rebuilds_since_reorder_);
    const std::size_t build_rows =
        io.writing() ? sim.build_position_.size() : io.length("simulation/build_position", 3);
    if (build_rows != 0 && build_rows != rows) {
      throw bad_input("kernel image: entry 'simulation/build_position' has " + std::to_string(build_rows) +
                      " rows, expected 0 or " + std::to_string(rows));
    }
    io.vec3s("simulation/build_position", sim.build_position_, build_rows);
    io.mat3("simulation/build_inverse_lattice", sim.build_inverse_lattice_);
    io.real("simulation/max_drift2", sim.max_drift2_);
    io.mat3("simulation/contact_sum", sim.contact_sum_);
    io.mat3("simulation/kinetic_sum", sim.kinetic_sum_);
    io.real("simulation/kinetic_energy", sim.kinetic_energy_);
    io.real("simulation/max_overlap_ratio", sim.max_overlap_ratio_);
    io.integer("simulation/max_overlap_pair", sim.max_overlap_pair_);
    io.real("simulation/stiffness_sum", sim.stiffness_sum_);
    io.real("simulation/mean_normal_force", sim.mean_normal_force_);
    io.real("simulation/step_friction_work", sim.step_friction_work_);
    io.real("simulation/step_damping_work", sim.step_damping_work_);
    io.real("simulation/step_local_damping_work", sim.step_local_damping_work_);
    io.real("simulation/step_rescale_work", sim.step_rescale_work_);
    io.real("simulation/step_body_damping_work", sim.step_body_damping_work_);
    io.reals("simulation/body_damping_rate", sim.body_damping_rate_,
             io.writing() ? sim.body_damping_rate_.size() : io.length("simulation/body_damping_rate"));

    // Everything else the kernel holds is derived from the above and recomputed here.
    if (!io.writing()) sim.refresh_derived();
  }
};

}  // namespace detail

KernelImage capture(const Simulation& simulation) {
  KernelImage image;
  Codec io(image, true);
  // transfer() only reads when writing; the const_cast lets one routine serve both directions.
  detail::CheckpointAccess::transfer(const_cast<Simulation&>(simulation), io);
  return image;
}

void restore(Simulation& simulation, const KernelImage& image) {
  // The codec never writes to the image when reading.
  Codec io(const_cast<KernelImage&>(image), false);
  detail::CheckpointAccess::transfer(simulation, io);
}

}  // namespace graintrace::dem
