// Shared scene builders for the dem tests: a pair of spheres in a cell, and a small random
// packing compacted by the isotropic servo.
#pragma once
#include <graintrace/contact/registry.hpp>
#include <graintrace/dem/dem.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace geom = graintrace::geom;

namespace graintrace::dem::testing {

inline constexpr double k_radius = 0.0825e-3;  ///< m, D50 / 2 of the paper

/// Options for a one-thread run (unit tests stay serial on a shared machine).
inline SimulationOptions single_thread() {
  SimulationOptions o;
  o.threads = 1;
  return o;
}

/// Two spheres of radius r, centres x1 and x2, in `cell`.
inline System two_spheres(const geom::PeriodicCell& cell, const Vec3& x1, const Vec3& x2, double r = k_radius) {
  System s;
  s.cell = cell;
  s.add_sphere(0, r, x1);
  s.add_sphere(1, r, x2);
  return s;
}

/// Same length and the same bytes (bit-identical doubles, including the sign of zero).
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Row of the particle with stable id `id`.
inline std::size_t row_of(const System& s, std::int64_t id) {
  for (std::size_t b = 0; b < s.particles.size(); ++b) {
    if (s.particles.id[b] == id) return b;
  }
  return s.particles.size();
}

/// A random gas of `count` spheres compacted by the isotropic servo to about `pressure` (Pa),
/// frictionless (so it reaches a dense, stable packing quickly, as the paper's e = 0.576 needs);
/// friction is restored to the material default afterwards.
inline System compacted_packing(std::int64_t count, double pressure, std::uint64_t seed, int threads = 1,
                                std::int64_t max_steps = 60000) {
  RandomGasOptions gas;
  gas.count = count;
  gas.seed = seed;
  gas.solid_fraction = 0.35;
  System system = random_gas(gas);
  const double friction = system.law.values["friction"];
  system.law.values["friction"] = 0.0;
  SimulationOptions options;
  options.local_damping = 0.7;
  options.threads = threads;
  Simulation sim(system, options);
  IsotropicServo servo({pressure, 8.0 * sim.time_step(), 2e-5 / sim.time_step()});
  sim.set_controller(&servo);
  int settled = 0;
  for (std::int64_t k = 0; k < max_steps && settled < 3; k += 500) {
    sim.step(500);
    settled = std::abs(servo.relative_error()) < 0.01 ? settled + 1 : 0;
  }
  system.cell.set_velocity_gradient(Mat3::Zero());
  system.law.values["friction"] = friction;
  return system;
}

}  // namespace graintrace::dem::testing
