// The benchmarks' reference scene: a jammed packing of 6400 spheres (radii uniform in
// [0.07, 0.095] mm, D50 ~ 0.165 mm as in the paper), Hertz-Mindlin with the paper's material
// (G 29 GPa, nu 0.15, mu 0.6), compacted isotropically to ~100 kPa by the servo (frictionless
// compaction, then mu = 0.6). Positions, radii, ids and H are cached in a raw binary file so
// repeated runs skip the compaction (minutes); velocities and contact history start at zero.
#pragma once
#include <graintrace/dem/dem.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace graintrace::bench {

using namespace graintrace::dem;

inline constexpr std::int64_t k_jammed_count = 6400;

/// Compact a random gas to ~100 kPa (frictionless, local damping 0.7), then set mu = 0.6.
inline System compact_jammed() {
  RandomGasOptions gas;
  gas.count = k_jammed_count;
  gas.min_radius = 0.070e-3;
  gas.max_radius = 0.095e-3;
  gas.solid_fraction = 0.35;
  gas.seed = 2024;
  System system = random_gas(gas);
  system.law.values["friction"] = 0.0;
  SimulationOptions options;
  options.local_damping = 0.7;
  options.threads = 1;
  Simulation sim(system, options);
  IsotropicServo servo({100e3, 8.0 * sim.time_step(), 2e-5 / sim.time_step()});
  sim.set_controller(&servo);
  int settled = 0;
  for (int k = 0; k < 400 && settled < 3; ++k) {
    sim.step(500);
    settled = std::abs(servo.relative_error()) < 0.01 ? settled + 1 : 0;
  }
  system.law.values["friction"] = 0.6;
  system.cell.set_velocity_gradient(Mat3::Zero());
  const Diagnostics d = compute_diagnostics(system);
  std::fprintf(stderr, "compacted %lld spheres: p %.4g Pa, e %.4f, Z %.3f after %lld steps\n",
               static_cast<long long>(k_jammed_count), d.pressure, d.void_ratio, d.coordination,
               static_cast<long long>(system.step));
  return system;
}

inline void save_jammed(const System& s, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  const std::int64_t n = static_cast<std::int64_t>(s.particles.size());
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(s.cell.lattice().data()), 9 * sizeof(double));
  for (std::size_t b = 0; b < s.particles.size(); ++b) {
    out.write(reinterpret_cast<const char*>(&s.particles.id[b]), sizeof(std::int64_t));
    out.write(reinterpret_cast<const char*>(&s.particles.radius[b]), sizeof(double));
    out.write(reinterpret_cast<const char*>(s.particles.position[b].data()), 3 * sizeof(double));
  }
}

inline bool load_jammed(System& s, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::int64_t n = 0;
  if (!in.read(reinterpret_cast<char*>(&n), sizeof n) || n != k_jammed_count) return false;
  Mat3 h;
  in.read(reinterpret_cast<char*>(h.data()), 9 * sizeof(double));
  s.cell = geom::PeriodicCell(h);
  for (std::int64_t k = 0; k < n; ++k) {
    std::int64_t id = 0;
    double r = 0.0;
    Vec3 x;
    in.read(reinterpret_cast<char*>(&id), sizeof id);
    in.read(reinterpret_cast<char*>(&r), sizeof r);
    in.read(reinterpret_cast<char*>(x.data()), 3 * sizeof(double));
    s.add_sphere(id, r, x);
  }
  return static_cast<bool>(in);
}

/// The cached packing at `path`, made (and cached) when the file is missing or stale.
inline System jammed_packing(const std::string& path) {
  System s;
  if (load_jammed(s, path)) return s;
  System c = compact_jammed();
  save_jammed(c, path);
  return c;
}

}  // namespace graintrace::bench
