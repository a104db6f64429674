// Shape table and union mass properties (see shape.hpp).
//
// Integration over the union's boundary. With div(p)/3 = 1, div(x_i p)/4 = x_i and
// div(x_i x_j p)/5 = x_i x_j, the volume, first and second moments of the union are
// (1/3, 1/4, 1/5) times the integral of (p.n) (1, p_i, p_i p_j) over its boundary, which is the
// part of each member's sphere lying outside every other member. On member k (centre c, radius
// r) a point is p = c + r u, n = u, dA = r^2 sin(theta) dtheta dphi. Member m covers the
// spherical cap u.a > cos(alpha) with a = (c_m - c)/|c_m - c| and
// cos(alpha) = (r^2 + d^2 - r_m^2) / (2 r d); on the latitude circle at theta that cap is the arc
// |phi - phi_a| < acos(kappa), kappa = (cos(alpha) - cos(theta) a_z) / (sin(theta) rho_a),
// rho_a = |(a_x, a_y)|, so the exposed arcs of each latitude are exact. The phi integrand is a
// trigonometric polynomial of degree 3, integrated by 8-point Gauss-Legendre on pieces of at most
// pi/4 (error far below rounding). The theta integrand is smooth except where a cap boundary is
// tangent to a latitude (theta_a +- alpha: square-root behaviour) and where two cap boundaries
// cross (kinks); those latitudes split [0, pi], and each piece is integrated by Gauss-Legendre in
// t with theta = a + (b - a)(1 - cos(pi t))/2, which removes the square-root endpoints (pieces of
// at most pi/8).
#include <graintrace/core/error.hpp>
#include <graintrace/geom/shape.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

namespace graintrace::geom {

namespace {

constexpr double k_pi = std::numbers::pi;

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from Chebyshev-like guesses).
struct GaussLegendre {
  std::vector<double> nodes, weights;
  explicit GaussLegendre(int n) {
    nodes.resize(static_cast<std::size_t>(n));
    weights.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      double x = std::cos(k_pi * (i + 0.75) / (n + 0.5));
      double dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = x;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (x * p1 - p0) / (x * x - 1.0);
        const double dx = p1 / dp;
        x -= dx;
        if (std::abs(dx) < 1e-16) break;
      }
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      nodes[static_cast<std::size_t>(i)] = x;
      weights[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
  }
};

/// The cap of member k's unit sphere covered by another member: u.axis > cos_half_angle.
struct Cap {
  Vec3 axis;
  double cos_half_angle;
};

/// Running sums of (p.n) (1, p, p p^T) dA.
struct Moments {
  double zeroth = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
};

/// Latitudes where two cap circles u.a1 = c1, u.a2 = c2 cross on the unit sphere.
void crossing_latitudes(const Cap& p, const Cap& q, std::vector<double>& out) {
  const double g = p.axis.dot(q.axis);
  const double s2 = 1.0 - g * g;
  if (s2 < 1e-14) return;
  const double x = (p.cos_half_angle - q.cos_half_angle * g) / s2;
  const double y = (q.cos_half_angle - p.cos_half_angle * g) / s2;
  const double rest = 1.0 - (x * x + y * y + 2.0 * x * y * g);
  if (rest < 0.0) return;
  const Vec3 normal = p.axis.cross(q.axis);
  const double z = std::sqrt(rest / normal.squaredNorm());
  for (const double sign : {-1.0, 1.0}) {
    const Vec3 u = x * p.axis + y * q.axis + sign * z * normal;
    out.push_back(std::acos(std::clamp(u.z(), -1.0, 1.0)));
  }
}

/// Exposed arcs of the latitude (sin_t, cos_t) of a unit sphere under `caps`, as [begin, end]
/// in [0, 2 pi]; empty when the whole latitude is covered.
void exposed_arcs(const std::vector<Cap>& caps, double sin_t, double cos_t, std::vector<std::pair<double, double>>& arcs,
                  std::vector<std::pair<double, double>>& covered) {
  arcs.clear();
  covered.clear();
  constexpr double two_pi = 2.0 * k_pi;
  for (const Cap& cap : caps) {
    const double rho = std::hypot(cap.axis.x(), cap.axis.y());
    const double along = cos_t * cap.axis.z();
    if (sin_t * rho < 1e-15) {
      if (along > cap.cos_half_angle) return;  // whole latitude inside
      continue;
    }
    const double kappa = (cap.cos_half_angle - along) / (sin_t * rho);
    if (kappa >= 1.0) continue;
    if (kappa <= -1.0) return;
    const double half = std::acos(kappa);
    double begin = std::atan2(cap.axis.y(), cap.axis.x()) - half;
    begin = std::fmod(begin, two_pi);
    if (begin < 0.0) begin += two_pi;
    const double end = begin + 2.0 * half;
    if (end > two_pi) {
      covered.emplace_back(begin, two_pi);
      covered.emplace_back(0.0, end - two_pi);
    } else {
      covered.emplace_back(begin, end);
    }
  }
  std::sort(covered.begin(), covered.end());
  double at = 0.0;
  for (const auto& [b, e] : covered) {
    if (b > at) arcs.emplace_back(at, b);
    at = std::max(at, e);
  }
  if (at < two_pi) arcs.emplace_back(at, two_pi);
}

void check_members(std::span<const SubSphere> spheres) {
  if (spheres.empty()) throw bad_input("shape: the member list is empty");
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    if (!spheres[k].centre.allFinite() || !(spheres[k].radius > 0.0) || !std::isfinite(spheres[k].radius)) {
      throw bad_input("shape: member " + std::to_string(k) + " has a non-finite centre or a non-positive radius");
    }
  }
}

}  // namespace

UnionMassProperties union_mass_properties(std::span<const SubSphere> spheres, int order) {
  check_members(spheres);
  if (order < 4 || order > 64) throw bad_input("union mass properties: order must lie in 4..64");
  const GaussLegendre theta_rule(order);
  const GaussLegendre phi_rule(8);
  Moments sum;
  std::vector<Cap> caps;
  std::vector<double> breaks;
  std::vector<std::pair<double, double>> arcs, covered;
  const std::size_t n = spheres.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& c = spheres[k].centre;
    const double r = spheres[k].radius;
    caps.clear();
    bool buried = false;
    for (std::size_t m = 0; m < n && !buried; ++m) {
      if (m == k) continue;
      const Vec3 e = spheres[m].centre - c;
      const double d = e.norm();
      const double rm = spheres[m].radius;
      // k inside m (an identical sphere counts as covering the later one).
      if (d + r < rm || (d + r == rm && (d > 0.0 || m < k))) {
        buried = true;
      } else if (d < r + rm && d + rm > r) {
        caps.push_back({e / d, (r * r + d * d - rm * rm) / (2.0 * r * d)});
      }
    }
    if (buried) continue;
    breaks.assign({0.0, k_pi});
    for (std::size_t a = 0; a < caps.size(); ++a) {
      const double theta_a = std::acos(std::clamp(caps[a].axis.z(), -1.0, 1.0));
      const double alpha = std::acos(std::clamp(caps[a].cos_half_angle, -1.0, 1.0));
      // Latitudes tangent to the cap's boundary (reflected through a pole the cap contains).
      breaks.push_back(std::abs(theta_a - alpha));
      breaks.push_back(theta_a + alpha <= k_pi ? theta_a + alpha : 2.0 * k_pi - (theta_a + alpha));
      for (std::size_t b = a + 1; b < caps.size(); ++b) crossing_latitudes(caps[a], caps[b], breaks);
    }
    for (double& t : breaks) t = std::clamp(t, 0.0, k_pi);
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end(), [](double a, double b) { return b - a < 1e-13; }),
                 breaks.end());
    // Pieces of at most pi/8 between breakpoints, each with the end-clustering substitution.
    std::vector<double> pieces;
    for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
      const int count = std::max(1, static_cast<int>(std::ceil((breaks[s + 1] - breaks[s]) / (0.125 * k_pi))));
      for (int c = 0; c < count; ++c) pieces.push_back(breaks[s] + (breaks[s + 1] - breaks[s]) * c / count);
    }
    pieces.push_back(k_pi);
    for (std::size_t s = 0; s + 1 < pieces.size(); ++s) {
      const double lo = pieces[s];
      const double hi = pieces[s + 1];
      if (!(hi > lo)) continue;
      for (int q = 0; q < order; ++q) {
        const double t = 0.5 * (theta_rule.nodes[static_cast<std::size_t>(q)] + 1.0);
        const double theta = lo + 0.5 * (hi - lo) * (1.0 - std::cos(k_pi * t));
        const double dtheta = 0.5 * (hi - lo) * k_pi * std::sin(k_pi * t) * 0.5 * theta_rule.weights[static_cast<std::size_t>(q)];
        const double sin_t = std::sin(theta);
        const double cos_t = std::cos(theta);
        exposed_arcs(caps, sin_t, cos_t, arcs, covered);
        const double area = r * r * sin_t * dtheta;
        for (const auto& [b, e] : arcs) {
          const int pieces = std::max(1, static_cast<int>(std::ceil((e - b) / (0.25 * k_pi))));
          const double h = (e - b) / pieces;
          for (int piece = 0; piece < pieces; ++piece) {
            const double mid = b + (piece + 0.5) * h;
            for (std::size_t g = 0; g < phi_rule.nodes.size(); ++g) {
              const double phi = mid + 0.5 * h * phi_rule.nodes[g];
              const double w = area * 0.5 * h * phi_rule.weights[g];
              const Vec3 u(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t);
              const Vec3 p = c + r * u;
              const double pn = p.dot(u) * w;
              sum.zeroth += pn;
              sum.first += pn * p;
              sum.second += pn * (p * p.transpose());
            }
          }
        }
      }
    }
  }
  UnionMassProperties out;
  out.volume = sum.zeroth / 3.0;
  out.centre = sum.first / (4.0 * out.volume);
  if (out.centre.norm() < 1e-13) out.centre.setZero();
  const Mat3 second = sum.second / 5.0;  // int x x^T dV about the input origin
  const Mat3 about_origin = second.trace() * Mat3::Identity() - second;
  const Vec3& g = out.centre;
  out.inertia = about_origin - out.volume * (g.squaredNorm() * Mat3::Identity() - g * g.transpose());
  out.inertia = 0.5 * (out.inertia + out.inertia.transpose()).eval();
  const double scale = out.inertia.trace() / 3.0;
  const Mat3 diagonal = out.inertia.diagonal().asDiagonal();
  if ((out.inertia - diagonal).cwiseAbs().maxCoeff() <= 1e-12 * scale) {
    // Already principal in the input axes: keep them (sorted ascending, kept right-handed).
    // An isotropic shape (cluster7: moments equal within 1e-12, relative) keeps the input axes
    // in their order, so rounding-level differences do not permute its body frame and its
    // members stay where /shapes puts them.
    std::array<int, 3> idx{0, 1, 2};
    const Vec3 d = out.inertia.diagonal();
    if (d.maxCoeff() - d.minCoeff() > 1e-12 * scale)
      std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return out.inertia(a, a) < out.inertia(b, b); });
    for (int a = 0; a < 3; ++a) {
      out.principal_moments[a] = out.inertia(idx[a], idx[a]);
      out.principal_axes.col(a) = Vec3::Unit(idx[a]);
    }
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat3> solver(out.inertia);
    out.principal_moments = solver.eigenvalues();
    out.principal_axes = solver.eigenvectors();
  }
  if (out.principal_axes.determinant() < 0.0) out.principal_axes.col(2) = -out.principal_axes.col(2).eval();
  // Moments equal within 1e-12 (relative) are made equal (their mean), so symmetric shapes stay so.
  const Vec3 pm = out.principal_moments;
  for (int a = 0; a < 2; ++a) {
    if (pm[a + 1] - pm[a] <= 1e-12 * scale) {
      const double mean = 0.5 * (pm[a] + pm[a + 1]);
      out.principal_moments[a] = out.principal_moments[a + 1] = mean;
    }
  }
  if (pm[2] - pm[0] <= 1e-12 * scale) out.principal_moments.setConstant(pm.sum() / 3.0);
  return out;
}

bool Shape::is_sphere() const {
  return spheres.size() == 1 && spheres[0].radius == 1.0 && spheres[0].centre.isZero(0.0);
}

Shape octahedral_cluster(const OctahedralCluster& c, std::string name) {
  const auto check = [](double v, const char* key) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw bad_input(std::string("octahedral cluster: key '") + key + "' must be positive and finite, found " +
                      std::to_string(v));
    }
  };
  check(c.central_radius, "central_radius");
  check(c.satellite_radius, "satellite_radius");
  check(c.satellite_distance, "satellite_distance");
  Shape shape{std::move(name), {SubSphere{Vec3::Zero(), c.central_radius}}};
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      Vec3 centre = Vec3::Zero();
      centre[axis] = sign * c.satellite_distance;
      shape.spheres.push_back({centre, c.satellite_radius});
    }
  }
  return shape;
}

BodyShape body_shape(const Shape& shape) {
  BodyShape body;
  if (shape.is_sphere()) {
    body.members = shape.spheres;
    return body;
  }
  const UnionMassProperties mp = union_mass_properties(shape.spheres);
  body.sphere = false;
  body.volume = mp.volume;
  body.principal_moments = mp.principal_moments;
  body.outer_radius = 0.0;
  for (const SubSphere& s : shape.spheres) {
    const Vec3 local = mp.principal_axes.transpose() * (s.centre - mp.centre);
    body.members.push_back({local, s.radius});
    body.outer_radius = std::max(body.outer_radius, local.norm() + s.radius);
  }
  return body;
}

ShapeTable::ShapeTable() {
  shapes_.push_back(sphere_shape());
  bodies_.push_back(body_shape(shapes_.back()));
}

std::int32_t ShapeTable::add(Shape shape) {
  if (shape.spheres.empty()) throw bad_input("shape table: shape '" + shape.name + "' has no sub-spheres");
  BodyShape body = body_shape(shape);
  shapes_.push_back(std::move(shape));
  bodies_.push_back(std::move(body));
  return static_cast<std::int32_t>(shapes_.size() - 1);
}

bool ShapeTable::spheres_only() const {
  for (const Shape& s : shapes_) {
    if (!s.is_sphere()) return false;
  }
  return true;
}

std::int32_t ShapeTable::find(const std::string& name) const {
  for (std::size_t k = 0; k < shapes_.size(); ++k) {
    if (shapes_[k].name == name) return static_cast<std::int32_t>(k);
  }
  return -1;
}

Shape sphere_shape() { return Shape{"sphere", {SubSphere{Vec3::Zero(), 1.0}}}; }

double sphere_mass(double radius, double density) {
  return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density;
}

double sphere_inertia(double radius, double density) {
  return 0.4 * sphere_mass(radius, density) * radius * radius;
}

MassProperties mass_properties(const BodyShape& shape, double size, double density) {
  if (shape.sphere) {
    const double i = sphere_inertia(size, density);
    return {sphere_mass(size, density), Vec3::Constant(i)};
  }
  const double s3 = size * size * size;
  return {density * shape.volume * s3, density * shape.principal_moments * (s3 * size * size)};
}

MassProperties mass_properties(const Shape& shape, double size, double density) {
  return mass_properties(body_shape(shape), size, density);
}

}  // namespace graintrace::geom
