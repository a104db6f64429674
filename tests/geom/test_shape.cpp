// Shapes and the mass properties of unions of overlapping spheres. Sources and tolerances:
// - solid sphere m = (4/3) pi r^3 rho, I = (2/5) m r^2 (exact; 1e-12 relative);
// - two overlapping spheres: union volume V1 + V2 - V_lens with the lens volume
//   pi (R + r - d)^2 (d^2 + 2 d r - 3 r^2 + 2 d R + 6 r R - 3 R^2) / (12 d) (Weisstein, "Sphere-Sphere
//   Intersection", MathWorld; Kern & Bland 1948, Solid Mensuration), and its centre of mass from the
//   two spherical caps the radical plane cuts off (cap of height h: volume pi h^2 (3R - h) / 3,
//   centroid 3 (2R - h)^2 / (4 (3R - h)) from the sphere's centre); 1e-6 relative;
// - two separate spheres: parallel-axis theorem (exact; 1e-10 relative);
// - the octahedral cluster: isotropic inertia by its cubic symmetry, products of inertia
//   < 1e-6 of the moments; volume against an independent estimate (exact union of x-intervals
//   along lines of a 600 x 600 midpoint grid) to 1e-3; the method's convergence with the
//   quadrature order (order 8 within 1e-6 of order 16, orders 16 and 32 within 1e-12), so the
//   default order's error is far below the 1e-4 the issue asks for;
// - an asymmetric four-sphere shape: orders 16 and 32 agree to 1e-12 in volume, centre and
//   inertia; its principal frame diagonalises the tensor; members re-centred on it have zero
//   centre and products of inertia.
#include <graintrace/core/error.hpp>
#include <graintrace/geom/shape.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>
#include <vector>

using namespace graintrace::geom;

namespace {

constexpr double k_pi = std::numbers::pi;

double ball(double r) { return 4.0 / 3.0 * k_pi * r * r * r; }

double lens_volume(double big, double small, double d) {
  const double a = big + small - d;
  return k_pi * a * a *
         (d * d + 2.0 * d * small - 3.0 * small * small + 2.0 * d * big + 6.0 * small * big - 3.0 * big * big) /
         (12.0 * d);
}

/// Volume of a union of spheres by exact x-interval unions on an n x n midpoint grid in (y, z).
double line_grid_volume(const std::vector<SubSphere>& spheres, int n) {
  double lo = 1e300, hi = -1e300;
  for (const SubSphere& s : spheres) {
    lo = std::min({lo, s.centre.y() - s.radius, s.centre.z() - s.radius});
    hi = std::max({hi, s.centre.y() + s.radius, s.centre.z() + s.radius});
  }
  const double h = (hi - lo) / n;
  double volume = 0.0;
  std::vector<std::pair<double, double>> intervals;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double y = lo + (i + 0.5) * h;
      const double z = lo + (j + 0.5) * h;
      intervals.clear();
      for (const SubSphere& s : spheres) {
        const double rho2 = (y - s.centre.y()) * (y - s.centre.y()) + (z - s.centre.z()) * (z - s.centre.z());
        if (rho2 < s.radius * s.radius) {
          const double w = std::sqrt(s.radius * s.radius - rho2);
          intervals.emplace_back(s.centre.x() - w, s.centre.x() + w);
        }
      }
      std::sort(intervals.begin(), intervals.end());
      double at = -1e300;
      for (const auto& [b, e] : intervals) {
        const double start = std::max(b, at);
        if (e > start) volume += (e - start) * h * h;
        at = std::max(at, e);
      }
    }
  }
  return volume;
}

}  // namespace

TEST(Shape, SphereMassAndInertiaClosedForm) {
  const double r = 0.0825e-3;
  const double m = 4.0 / 3.0 * k_pi * r * r * r * 2650.0;
  EXPECT_NEAR(sphere_mass(r), m, 1e-14 * m);
  EXPECT_NEAR(sphere_inertia(r), 0.4 * m * r * r, 1e-14 * 0.4 * m * r * r);
  const MassProperties mp = mass_properties(sphere_shape(), r);
  EXPECT_NEAR(mp.mass, m, 1e-14 * m);
  EXPECT_NEAR(mp.inertia[2], 0.4 * m * r * r, 1e-14 * 0.4 * m * r * r);
}

TEST(Shape, UnionOfOneSphereIsTheSolidSphere) {
  const double r = 0.7;
  const Vec3 c(0.1, -0.2, 0.3);
  const std::vector<SubSphere> one{{c, r}};
  const UnionMassProperties mp = union_mass_properties(one);
  EXPECT_NEAR(mp.volume, ball(r), 1e-12 * ball(r));
  EXPECT_NEAR((mp.centre - c).norm(), 0.0, 1e-12);
  const double moment = 0.4 * ball(r) * r * r;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mp.principal_moments[a], moment, 1e-12 * moment);
    for (int b = 0; b < 3; ++b) {
      if (a != b) {
        EXPECT_NEAR(mp.inertia(a, b), 0.0, 1e-12 * moment);
      }
    }
  }
}

TEST(Shape, TwoOverlappingSpheresMatchTheLensClosedForm) {
  // The cluster's own central sphere and one satellite (Kuhn's 0.8 / 0.6 at 0.64), along x, and
  // a generic pair along a skew axis.
  struct Case {
    double big, small, d;
    Vec3 axis;
  };
  for (const Case& k : {Case{0.8, 0.6, 0.64, Vec3::UnitX()}, Case{1.0, 0.7, 1.2, Vec3(1.0, 2.0, -0.5).normalized()}}) {
    const Vec3 c1(0.05, 0.1, -0.02);
    const Vec3 c2 = c1 + k.d * k.axis;
    const std::vector<SubSphere> pair{{c1, k.big}, {c2, k.small}};
    const UnionMassProperties mp = union_mass_properties(pair);
    const double lens = lens_volume(k.big, k.small, k.d);
    const double expected = ball(k.big) + ball(k.small) - lens;
    EXPECT_NEAR(mp.volume, expected, 1e-6 * expected) << "R " << k.big << " r " << k.small << " d " << k.d;
    // Centre of mass: union = S1 + S2 - (cap of S1 beyond the radical plane + cap of S2 before it).
    const double a = (k.d * k.d - k.small * k.small + k.big * k.big) / (2.0 * k.d);  // plane from c1
    const double h1 = k.big - a;
    const double h2 = k.small - (k.d - a);
    const double v1 = k_pi * h1 * h1 * (3.0 * k.big - h1) / 3.0;
    const double v2 = k_pi * h2 * h2 * (3.0 * k.small - h2) / 3.0;
    EXPECT_NEAR(v1 + v2, lens, 1e-12 * lens);
    const double x1 = 3.0 * (2.0 * k.big - h1) * (2.0 * k.big - h1) / (4.0 * (3.0 * k.big - h1));
    const double x2 = k.d - 3.0 * (2.0 * k.small - h2) * (2.0 * k.small - h2) / (4.0 * (3.0 * k.small - h2));
    const double along = (ball(k.small) * k.d - v1 * x1 - v2 * x2) / expected;  // from c1
    const Vec3 centre = c1 + along * k.axis;
    EXPECT_NEAR((mp.centre - centre).norm(), 0.0, 1e-6 * k.d);
    // Axial symmetry: the moment about the line of centres is the smallest or largest, and the
    // other two are equal.
    const Vec3 axial = mp.inertia * k.axis;
    EXPECT_NEAR((axial - axial.dot(k.axis) * k.axis).norm(), 0.0, 1e-9 * mp.inertia.trace());
  }
}

TEST(Shape, TwoSeparateSpheresFollowTheParallelAxisTheorem) {
  const std::vector<SubSphere> pair{{Vec3(-1.0, 0.0, 0.0), 0.5}, {Vec3(1.5, 0.0, 0.0), 0.4}};
  const UnionMassProperties mp = union_mass_properties(pair);
  const double v1 = ball(0.5), v2 = ball(0.4);
  const double xc = (v1 * -1.0 + v2 * 1.5) / (v1 + v2);
  EXPECT_NEAR(mp.volume, v1 + v2, 1e-12 * (v1 + v2));
  EXPECT_NEAR(mp.centre.x(), xc, 1e-12);
  const double own = 0.4 * v1 * 0.25 + 0.4 * v2 * 0.16;
  const double transverse = own + v1 * (xc + 1.0) * (xc + 1.0) + v2 * (1.5 - xc) * (1.5 - xc);
  EXPECT_NEAR(mp.inertia(0, 0), own, 1e-10 * own);
  EXPECT_NEAR(mp.inertia(1, 1), transverse, 1e-10 * transverse);
  EXPECT_NEAR(mp.inertia(2, 2), transverse, 1e-10 * transverse);
  EXPECT_NEAR(mp.principal_moments[0], own, 1e-10 * own);
}

TEST(Shape, OctahedralClusterIsIsotropicAndConverged) {
  const Shape cluster = octahedral_cluster();
  ASSERT_EQ(cluster.spheres.size(), 7u);
  const UnionMassProperties mp = union_mass_properties(cluster.spheres, 16);
  std::printf("octahedral cluster (0.8, 0.6 at 0.64): V = %.12f  I = %.12f %.12f %.12f  products %.2e %.2e %.2e\n",
              mp.volume, mp.inertia(0, 0), mp.inertia(1, 1), mp.inertia(2, 2), mp.inertia(0, 1), mp.inertia(0, 2),
              mp.inertia(1, 2));
  const double moment = mp.inertia(0, 0);
  EXPECT_NEAR(mp.inertia(1, 1), moment, 1e-6 * moment);
  EXPECT_NEAR(mp.inertia(2, 2), moment, 1e-6 * moment);
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) EXPECT_LT(std::abs(mp.inertia(a, b)), 1e-6 * moment);
  }
  EXPECT_TRUE(mp.isotropic());
  EXPECT_LT(mp.centre.norm(), 1e-12);
  // Convergence with the quadrature order.
  double previous = 0.0;
  for (int order : {8, 16, 32}) {
    const UnionMassProperties o = union_mass_properties(cluster.spheres, order);
    std::printf("  order %2d: V = %.15f  I = %.15f\n", order, o.volume, o.principal_moments[0]);
    if (order == 16) {
      EXPECT_NEAR(o.volume, previous, 1e-6 * previous);  // order 8 is already close
    } else if (order == 32) {
      EXPECT_NEAR(o.volume, previous, 1e-12 * previous);  // order 16 is converged
    }
    previous = o.volume;
  }
  // The overlaps matter: the members' volumes summed over-count the union by about 64 %.
  double members = 0.0;
  for (const SubSphere& s : cluster.spheres) members += ball(s.radius);
  EXPECT_NEAR(members / mp.volume, 1.64, 0.01);
  // Independent estimate (exact along x, midpoint in y and z).
  const double grid = line_grid_volume(cluster.spheres, 600);
  std::printf("  line-grid 600^2 estimate V = %.6f\n", grid);
  EXPECT_NEAR(mp.volume, grid, 1e-3 * grid);
  // Kernel form: scaled per particle as rho V r^3 and rho J r^5.
  ShapeTable table;
  const std::int32_t index = table.add(cluster);
  const BodyShape& body = table.body(index);
  EXPECT_FALSE(body.sphere);
  EXPECT_NEAR(body.outer_radius, 1.24, 1e-12);
  const double r = 0.0825e-3;
  const MassProperties scaled = mass_properties(body, r, 2650.0);
  EXPECT_NEAR(scaled.mass, 2650.0 * mp.volume * r * r * r, 1e-12 * scaled.mass);
  EXPECT_NEAR(scaled.inertia[1], 2650.0 * moment * std::pow(r, 5), 1e-9 * scaled.inertia[1]);
}

TEST(Shape, AsymmetricShapeHasAPrincipalFrame) {
  const std::vector<SubSphere> members{{Vec3(0.0, 0.0, 0.0), 1.0}, {Vec3(0.9, 0.0, 0.0), 0.6},
                                       {Vec3(0.0, 0.5, 0.1), 0.5}, {Vec3(0.2, 0.1, 0.7), 0.45}};
  const UnionMassProperties mp = union_mass_properties(members);
  const Mat3 diagonal = mp.principal_axes.transpose() * mp.inertia * mp.principal_axes;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(diagonal(a, a), mp.principal_moments[a], 1e-12 * mp.inertia.trace());
    for (int b = 0; b < 3; ++b) {
      if (a != b) {
        EXPECT_NEAR(diagonal(a, b), 0.0, 1e-12 * mp.inertia.trace());
      }
    }
  }
  EXPECT_GT(mp.principal_axes.determinant(), 0.0);
  EXPECT_LT(mp.principal_moments[0], mp.principal_moments[1]);
  EXPECT_LT(mp.principal_moments[1], mp.principal_moments[2]);
  EXPECT_NEAR(mp.volume, line_grid_volume(members, 400), 2e-3 * mp.volume);
  const UnionMassProperties fine = union_mass_properties(members, 32);
  EXPECT_NEAR(fine.volume, mp.volume, 1e-12 * mp.volume);
  EXPECT_LT((fine.centre - mp.centre).norm(), 1e-12);
  EXPECT_LT((fine.inertia - mp.inertia).norm(), 1e-12 * mp.inertia.norm());
  // Members in the kernel's frame: centred on the centre of mass.
  Shape shape{"bumpy", members};
  const BodyShape body = body_shape(shape);
  const UnionMassProperties again = union_mass_properties(body.members);
  EXPECT_LT(again.centre.norm(), 1e-12);
  EXPECT_NEAR(again.inertia(0, 1), 0.0, 1e-10 * mp.inertia.trace());
}

TEST(Shape, TableHoldsSphereAndAcceptsClusters) {
  ShapeTable table;
  EXPECT_TRUE(table.spheres_only());
  EXPECT_EQ(table.find("sphere"), 0);
  EXPECT_EQ(table.add(octahedral_cluster()), 1);
  EXPECT_EQ(table[1].spheres.size(), 7u);
  EXPECT_FALSE(table.spheres_only());
  EXPECT_EQ(table.find("cluster7"), 1);
  EXPECT_THROW((void)table.add(Shape{"empty", {}}), graintrace::Error);
  EXPECT_THROW((void)octahedral_cluster({0.8, -0.6, 0.64}), graintrace::Error);
  EXPECT_THROW((void)union_mass_properties(std::vector<SubSphere>{{Vec3::Zero(), 0.0}}), graintrace::Error);
}

// The isotropic octahedral cluster keeps its input axes as the body frame (rounding-level
// differences of its three equal moments must not permute them): the kernel's members are
// /shapes' members, in place and in order.
TEST(Shape, IsotropicClusterKeepsItsInputAxesAsTheBodyFrame) {
  const Shape shape = octahedral_cluster();
  const BodyShape body = body_shape(shape);
  ASSERT_EQ(body.members.size(), shape.spheres.size());
  for (std::size_t k = 0; k < shape.spheres.size(); ++k) {
    EXPECT_LT((body.members[k].centre - shape.spheres[k].centre).norm(), 1e-15) << "member " << k;
    EXPECT_EQ(body.members[k].radius, shape.spheres[k].radius);
  }
}
