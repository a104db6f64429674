#include "graintrace/packing/random_packing.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "graintrace/core/error.hpp"
#include "graintrace/core/params.hpp"

namespace graintrace::packing {

namespace {

/// Bins of a periodic cell in fractional coordinates; each bin at least `reach` wide.
class BinGrid {
 public:
  BinGrid(const Eigen::Matrix3d& cell, double reach) : cell_(cell), inverse_(cell.inverse()) {
    for (int a = 0; a < 3; ++a) {
      // Width of the cell across the planes spanned by the other two lattice vectors.
      const double width = 1.0 / inverse_.row(a).norm();
      bins_[a] = std::max(1, static_cast<int>(std::floor(width / reach)));
    }
    heads_.assign(static_cast<std::size_t>(bins_[0]) * bins_[1] * bins_[2], -1);
  }
  [[nodiscard]] std::array<int, 3> bin_of(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d s = inverse_ * x;
    std::array<int, 3> b{};
    for (int a = 0; a < 3; ++a) {
      const double f = s[a] - std::floor(s[a]);
      b[a] = std::min(bins_[a] - 1, static_cast<int>(f * bins_[a]));
    }
    return b;
  }
  void insert(std::size_t index, const Eigen::Vector3d& x) {
    if (next_.size() <= index) next_.resize(index + 1, -1);
    const auto b = bin_of(x);
    const std::size_t slot = flat(b[0], b[1], b[2]);
    next_[index] = heads_[slot];
    heads_[slot] = static_cast<std::int64_t>(index);
  }
  /// Calls f(j) for every stored index in the bins around x (each bin once).
  template <typename F>
  void for_neighbours(const Eigen::Vector3d& x, F&& f) const {
    const auto b = bin_of(x);
    std::array<std::array<int, 3>, 3> ranges{};
    std::array<int, 3> counts{};
    for (int a = 0; a < 3; ++a) {
      if (bins_[a] < 3) {
        counts[a] = bins_[a];
        for (int k = 0; k < bins_[a]; ++k) ranges[a][k] = k;
      } else {
        counts[a] = 3;
        for (int k = 0; k < 3; ++k) ranges[a][k] = (b[a] + k - 1 + bins_[a]) % bins_[a];
      }
    }
    for (int i = 0; i < counts[0]; ++i)
      for (int j = 0; j < counts[1]; ++j)
        for (int k = 0; k < counts[2]; ++k)
          for (std::int64_t n = heads_[flat(ranges[0][i], ranges[1][j], ranges[2][k])]; n >= 0;
               n = next_[static_cast<std::size_t>(n)])
            f(static_cast<std::size_t>(n));
  }
  /// Minimum-image separation x - y.
  [[nodiscard]] Eigen::Vector3d separation(const Eigen::Vector3d& x, const Eigen::Vector3d& y) const {
    Eigen::Vector3d s = inverse_ * (x - y);
    for (int a = 0; a < 3; ++a) s[a] -= std::round(s[a]);
    return cell_ * s;
  }

 private:
  [[nodiscard]] std::size_t flat(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * bins_[1] + j) * bins_[2] + k;
  }
  Eigen::Matrix3d cell_, inverse_;
  std::array<int, 3> bins_{};
  std::vector<std::int64_t> heads_, next_;
};

Eigen::Matrix3d cell_matrix(const io::ParticleData& p) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.cell.data());
}

double sphere_volume(double radius) { return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius; }

/// Every particle's member spheres in world coordinates (the kernel's body frame: members about
/// the centre of mass in principal axes, turned by the orientation).
struct MemberCloud {
  std::vector<Eigen::Vector3d> position;
  std::vector<double> radius;
  std::vector<std::size_t> owner;  ///< particle row
};

MemberCloud members_of(const io::ParticleData& p) {
  std::vector<geom::BodyShape> bodies;
  for (const geom::Shape& shape : shapes_of(p.shapes)) bodies.push_back(geom::body_shape(shape));
  MemberCloud cloud;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto species = static_cast<std::size_t>(p.species[k]);
    if (species >= bodies.size())
      throw bad_input("overlap check: particle id " + std::to_string(p.id[k]) + " refers to a missing shape");
    const Eigen::Quaterniond q(p.orientation[4 * k], p.orientation[4 * k + 1], p.orientation[4 * k + 2],
                               p.orientation[4 * k + 3]);
    const Eigen::Vector3d x(p.position[3 * k], p.position[3 * k + 1], p.position[3 * k + 2]);
    for (const geom::SubSphere& m : bodies[species].members) {
      cloud.position.push_back(x + q * (m.centre * p.radius[k]));
      cloud.radius.push_back(m.radius * p.radius[k]);
      cloud.owner.push_back(k);
    }
  }
  return cloud;
}

io::ShapeTable cluster_table(const geom::Shape& cluster) {
  io::ShapeTable table = io::ShapeTable::single_sphere();
  table.name.push_back(cluster.name);
  for (const geom::SubSphere& s : cluster.spheres) {
    for (int a = 0; a < 3; ++a) table.sphere_center.push_back(s.centre[a]);
    table.sphere_radius.push_back(s.radius);
  }
  table.sphere_offset.push_back(static_cast<std::int64_t>(table.sphere_radius.size()));
  return table;
}

}  // namespace

std::vector<geom::Shape> shapes_of(const io::ShapeTable& table) {
  std::vector<geom::Shape> shapes;
  for (std::size_t s = 0; s < table.name.size(); ++s) {
    geom::Shape shape{table.name[s], {}};
    for (auto k = table.sphere_offset[s]; k < table.sphere_offset[s + 1]; ++k) {
      const auto u = static_cast<std::size_t>(k);
      shape.spheres.push_back({geom::Vec3(table.sphere_center[3 * u], table.sphere_center[3 * u + 1],
                                          table.sphere_center[3 * u + 2]),
                               table.sphere_radius[u]});
    }
    shapes.push_back(std::move(shape));
  }
  return shapes;
}

namespace {

io::ParticleData make_random_cluster_packing(const RandomPackingSpec& spec) {
  const geom::Shape shape = geom::octahedral_cluster(spec.cluster);
  const geom::BodyShape body = geom::body_shape(shape);
  const auto n = static_cast<std::size_t>(spec.count);
  Rng rng(spec.seed);
  io::ParticleData p;
  p.resize(n);
  p.shapes = cluster_table(shape);
  p.density = spec.density;
  double solid_volume = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = 0.5 * spec.sizes.sample(rng);  // nominal radius: half the drawn size
    p.id[k] = static_cast<std::int64_t>(k);
    p.species[k] = 1;
    p.radius[k] = r;
    p.mass[k] = spec.density * body.volume * r * r * r;
    solid_volume += body.volume * r * r * r;
  }
  const double side = std::cbrt(solid_volume / spec.solid_fraction);
  p.cell = {side, 0, 0, 0, side, 0, 0, 0, side};
  const Eigen::Matrix3d cell = cell_matrix(p);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.radius[a] > p.radius[b]; });
  const double max_outer = body.outer_radius * p.radius[order.front()];
  BinGrid grid(cell, 2 * max_outer);
  std::vector<Eigen::Vector3d> members(n * body.members.size());  // world member centres of placed particles
  std::vector<Eigen::Vector3d> trial(body.members.size());
  for (std::size_t placed = 0; placed < n; ++placed) {
    const std::size_t k = order[placed];
    const double rk = p.radius[k];
    bool accepted = false;
    Eigen::Vector3d x;
    Eigen::Quaterniond q;
    for (std::int64_t attempt = 0; attempt < spec.max_attempts && !accepted; ++attempt) {
      x = cell * Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform());
      double c[4];
      for (double& value : c) value = rng.normal();  // uniform orientation (Marsaglia 1972)
      q = Eigen::Quaterniond(c[0], c[1], c[2], c[3]).normalized();
      for (std::size_t m = 0; m < body.members.size(); ++m) trial[m] = x + q * (body.members[m].centre * rk);
      accepted = true;
      grid.for_neighbours(x, [&](std::size_t j) {
        if (!accepted) return;
        const Eigen::Vector3d y(p.position[3 * j], p.position[3 * j + 1], p.position[3 * j + 2]);
        const double reach = body.outer_radius * (rk + p.radius[j]);
        if (grid.separation(x, y).squaredNorm() >= reach * reach) return;
        for (std::size_t a = 0; a < body.members.size() && accepted; ++a) {
          for (std::size_t b = 0; b < body.members.size(); ++b) {
            const double touch = body.members[a].radius * rk + body.members[b].radius * p.radius[j];
            if (grid.separation(trial[a], members[j * body.members.size() + b]).squaredNorm() < touch * touch) {
              accepted = false;
              break;
            }
          }
        }
      });
    }
    if (!accepted)
      throw bad_input("key 'solid_fraction': " + format_real(spec.solid_fraction) +
                      " is too dense for random placement of clusters: cluster " + std::to_string(placed + 1) +
                      " of " + std::to_string(n) + " found no free place in " + std::to_string(spec.max_attempts) +
                      " attempts; use a lower solid_fraction and densify with gt-compact");
    for (int a = 0; a < 3; ++a) p.position[3 * k + a] = x[a];
    p.orientation[4 * k] = q.w();
    p.orientation[4 * k + 1] = q.x();
    p.orientation[4 * k + 2] = q.y();
    p.orientation[4 * k + 3] = q.z();
    for (std::size_t m = 0; m < body.members.size(); ++m) members[k * body.members.size() + m] = trial[m];
    grid.insert(k, x);
  }
  return p;
}

}  // namespace

io::ParticleData make_random_packing(const RandomPackingSpec& spec) {
  if (spec.count <= 0) throw bad_input("key 'count': must be positive, found " + std::to_string(spec.count));
  if (!(spec.solid_fraction > 0))
    throw bad_input("key 'solid_fraction': must be positive, found " + format_real(spec.solid_fraction));
  if (spec.solid_fraction > max_random_solid_fraction)
    throw bad_input("key 'solid_fraction': " + format_real(spec.solid_fraction) +
                    " cannot be reached by random placement (random sequential addition saturates near 0.38 "
                    "for equal spheres); generate a looser packing and densify it with gt-compact");
  if (!(spec.density > 0)) throw bad_input("key 'density': must be positive, found " + format_real(spec.density));
  if (spec.max_attempts <= 0) throw bad_input("key 'max_attempts': must be positive");
  if (spec.shape != "sphere" && spec.shape != "cluster7")
    throw bad_input("key 'shape': expected sphere or cluster7 (the octahedral 7-sphere cluster), found '" + spec.shape +
                    "'");
  if (spec.shape == "cluster7") return make_random_cluster_packing(spec);

  const auto n = static_cast<std::size_t>(spec.count);
  Rng rng(spec.seed);
  io::ParticleData p;
  p.resize(n);
  p.shapes = io::ShapeTable::single_sphere();
  p.density = spec.density;
  double solid_volume = 0;
  for (std::size_t k = 0; k < n; ++k) {
    p.id[k] = static_cast<std::int64_t>(k);
    p.radius[k] = 0.5 * spec.sizes.sample(rng);
    p.mass[k] = spec.density * sphere_volume(p.radius[k]);
    solid_volume += sphere_volume(p.radius[k]);
  }
  const double side = std::cbrt(solid_volume / spec.solid_fraction);
  p.cell = {side, 0, 0, 0, side, 0, 0, 0, side};
  const Eigen::Matrix3d cell = cell_matrix(p);

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.radius[a] > p.radius[b]; });
  const double max_radius = p.radius[order.front()];
  BinGrid grid(cell, 2 * max_radius);
  for (std::size_t placed = 0; placed < n; ++placed) {
    const std::size_t k = order[placed];
    bool accepted = false;
    Eigen::Vector3d x;
    for (std::int64_t attempt = 0; attempt < spec.max_attempts && !accepted; ++attempt) {
      x = cell * Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform());
      accepted = true;
      grid.for_neighbours(x, [&](std::size_t j) {
        if (!accepted) return;
        const Eigen::Vector3d y(p.position[3 * j], p.position[3 * j + 1], p.position[3 * j + 2]);
        const double reach = p.radius[k] + p.radius[j];
        if (grid.separation(x, y).squaredNorm() < reach * reach) accepted = false;
      });
    }
    if (!accepted)
      throw bad_input("key 'solid_fraction': " + format_real(spec.solid_fraction) +
                      " is too dense for random placement: sphere " + std::to_string(placed + 1) + " of " +
                      std::to_string(n) + " found no free place in " + std::to_string(spec.max_attempts) +
                      " attempts; use a lower solid_fraction and densify with gt-compact");
    for (int a = 0; a < 3; ++a) p.position[3 * k + a] = x[a];
    grid.insert(k, x);
  }
  return p;
}

double sphere_solid_fraction(const io::ParticleData& particles) {
  double solids = 0;
  for (double r : particles.radius) solids += sphere_volume(r);
  return solids / std::abs(cell_matrix(particles).determinant());
}

double solid_fraction(const io::ParticleData& particles) {
  const std::vector<geom::Shape> shapes = shapes_of(particles.shapes);
  bool spheres = true;
  for (const geom::Shape& shape : shapes) spheres = spheres && shape.is_sphere();
  if (spheres) return sphere_solid_fraction(particles);
  std::vector<double> volume;
  for (const geom::Shape& shape : shapes) volume.push_back(geom::body_shape(shape).volume);
  double solids = 0;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const double r = particles.radius[k];
    solids += volume.at(static_cast<std::size_t>(particles.species[k])) * r * r * r;
  }
  return solids / std::abs(cell_matrix(particles).determinant());
}

OverlapReport find_overlaps(const io::ParticleData& particles) {
  OverlapReport report;
  if (particles.size() == 0) return report;
  const Eigen::Matrix3d cell = cell_matrix(particles);
  if (!cell.allFinite() || !(cell.determinant() > 0))
    throw bad_input("overlap check: the cell is not finite or has no positive volume");
  for (std::size_t k = 0; k < particles.size(); ++k)
    if (!std::isfinite(particles.radius[k]) || !(particles.radius[k] > 0) || !std::isfinite(particles.position[3 * k]) ||
        !std::isfinite(particles.position[3 * k + 1]) || !std::isfinite(particles.position[3 * k + 2]))
      throw bad_input("overlap check: particle id " + std::to_string(particles.id[k]) +
                      " has a non-finite position or a non-positive radius");
  // Member spheres (a sphere's only member is itself); pairs within one particle are skipped.
  const MemberCloud cloud = members_of(particles);
  const double max_radius = *std::max_element(cloud.radius.begin(), cloud.radius.end());
  BinGrid grid(cell, 2 * max_radius);
  for (std::size_t k = 0; k < cloud.radius.size(); ++k) {
    const Eigen::Vector3d& x = cloud.position[k];
    grid.for_neighbours(x, [&](std::size_t j) {
      if (cloud.owner[j] == cloud.owner[k]) return;
      const double reach = cloud.radius[k] + cloud.radius[j];
      const double gap = grid.separation(x, cloud.position[j]).norm() - reach;
      if (gap < 0) {
        ++report.overlapping_pairs;
        const double relative = -gap / std::min(cloud.radius[k], cloud.radius[j]);
        if (relative > report.max_relative_overlap) {
          report = {relative, cloud.owner[j], cloud.owner[k], report.overlapping_pairs};
        }
      }
    });
    grid.insert(k, x);
  }
  return report;
}

}  // namespace graintrace::packing
