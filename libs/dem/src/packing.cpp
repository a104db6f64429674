// Random sequential insertion of spheres in a periodic cube (see packing.hpp). Uses a bin grid
// so insertion is O(N); larger spheres are placed first.
#include <graintrace/core/error.hpp>
#include <graintrace/core/rng.hpp>
#include <graintrace/dem/packing.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

namespace graintrace::dem {

System random_gas(const RandomGasOptions& o) {
  if (o.count <= 0 || !(o.min_radius > 0.0) || o.max_radius < o.min_radius || !(o.solid_fraction > 0.0)) {
    throw bad_input("random gas: count, radii and solid fraction must be positive (min_radius <= max_radius)");
  }
  Rng rng(o.seed);
  const bool sphere = o.shape.is_sphere();
  const geom::BodyShape body = geom::body_shape(o.shape);
  const double reach_factor = body.outer_radius;  // 1 for spheres
  std::vector<double> radii(static_cast<std::size_t>(o.count));
  double solid = 0.0;
  for (double& r : radii) {
    r = rng.uniform(o.min_radius, o.max_radius);
    solid += sphere ? 4.0 / 3.0 * std::numbers::pi * r * r * r : body.volume * r * r * r;
  }
  std::sort(radii.begin(), radii.end(), std::greater<>());
  const double side = std::cbrt(solid / o.solid_fraction);
  System system;
  system.set_law(contact::make_law(o.model, {}, "random gas"));
  system.cell = geom::PeriodicCell::box(side, side, side);
  const std::int32_t species = sphere ? 0 : system.shapes.add(o.shape);

  const int bins = std::max(1, static_cast<int>(side / (2.0 * reach_factor * o.max_radius)));
  const double bin_size = side / bins;
  std::vector<std::vector<std::int32_t>> grid(static_cast<std::size_t>(bins) * bins * bins);
  std::vector<Vec3> placed;
  std::vector<Quat> placed_orientation;
  auto bin_index = [&](int a, int b, int c) {
    auto wrap = [&](int k) { return ((k % bins) + bins) % bins; };
    return static_cast<std::size_t>(wrap(a) + bins * (wrap(b) + bins * wrap(c)));
  };
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const double r = radii[k];
    bool ok = false;
    Quat q = Quat::Identity();
    for (int attempt = 0; attempt < 100000 && !ok; ++attempt) {
      const Vec3 x(rng.uniform(0.0, side), rng.uniform(0.0, side), rng.uniform(0.0, side));
      if (!sphere) {
        // Uniform random orientation: a normalised 4-d Gaussian (Marsaglia 1972).
        double c[4];
        for (double& value : c) value = rng.normal();  // in order (argument order is unspecified)
        q = Quat(c[0], c[1], c[2], c[3]).normalized();
      }
      const int b0 = static_cast<int>(x[0] / bin_size);
      const int b1 = static_cast<int>(x[1] / bin_size);
      const int b2 = static_cast<int>(x[2] / bin_size);
      ok = true;
      for (int d2 = -1; d2 <= 1 && ok; ++d2) {
        for (int d1 = -1; d1 <= 1 && ok; ++d1) {
          for (int d0 = -1; d0 <= 1 && ok; ++d0) {
            for (std::int32_t other : grid[bin_index(b0 + d0, b1 + d1, b2 + d2)]) {
              Vec3 d = placed[static_cast<std::size_t>(other)] - x;
              for (int a = 0; a < 3; ++a) d[a] -= side * std::round(d[a] / side);
              const auto o_row = static_cast<std::size_t>(other);
              const double reach = reach_factor * (r + radii[o_row]);
              if (d.squaredNorm() < reach * reach) {
                // Clusters: apart unless two members (of the two particles) overlap.
                for (std::size_t a = 0; !sphere && ok && a < body.members.size(); ++a) {
                  const Vec3 arm = q * (body.members[a].centre * r);
                  for (const geom::SubSphere& m : body.members) {
                    const Vec3 sep = d + placed_orientation[o_row] * (m.centre * radii[o_row]) - arm;
                    const double touch = body.members[a].radius * r + m.radius * radii[o_row];
                    if (sep.squaredNorm() < touch * touch) {
                      ok = false;
                      break;
                    }
                  }
                }
                if (sphere) ok = false;
              }
              if (!ok) break;
            }
          }
        }
      }
      if (ok) {
        placed.push_back(x);
        placed_orientation.push_back(q);
        grid[bin_index(b0, b1, b2)].push_back(static_cast<std::int32_t>(k));
        if (sphere) {
          system.add_sphere(static_cast<std::int64_t>(k), r, x);
        } else {
          system.add_particle(static_cast<std::int64_t>(k), species, r, x, q);
        }
      }
    }
    if (!ok) {
      throw bad_input("random gas: could not place sphere " + std::to_string(k) + " of " + std::to_string(o.count) +
                      " at solid fraction " + std::to_string(o.solid_fraction) + "; lower it");
    }
  }
  return system;
}

}  // namespace graintrace::dem
