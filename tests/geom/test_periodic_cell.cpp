// Periodic cell: fractional coordinates, wrapping, minimum image across every face, edge and
// corner, volume, and the affine velocity field. Sources: exact linear algebra (tolerance
// 1e-12 relative) and, for H' = L H, the exponential solution H(t) = exp(L t) H0 (first-order
// integrator, tolerance O(dt)).
#include <graintrace/geom/periodic_cell.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace graintrace::geom;

namespace {
Mat3 skewed_lattice() {
  Mat3 h;
  h << 2.0, 0.3, -0.2,
       0.0, 1.8, 0.25,
       0.1, 0.0, 2.2;
  return h;
}
}  // namespace

TEST(PeriodicCell, VolumeIsDeterminantExact) {
  const PeriodicCell cell(skewed_lattice());
  EXPECT_NEAR(cell.volume(), skewed_lattice().determinant(), 1e-14);
  const PeriodicCell box = PeriodicCell::box(1.0, 2.0, 3.0);
  EXPECT_DOUBLE_EQ(box.volume(), 6.0);
  EXPECT_NEAR(box.face_widths()[1], 2.0, 1e-15);
}

TEST(PeriodicCell, FractionalRoundTripExact1e12) {
  const PeriodicCell cell(skewed_lattice());
  const Vec3 x(0.7, -1.3, 4.1);
  EXPECT_LT((cell.to_cartesian(cell.to_fractional(x)) - x).norm(), 1e-12);
}

TEST(PeriodicCell, WrapAcrossEveryFaceEdgeCornerExact1e12) {
  const PeriodicCell cell(skewed_lattice());
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        const Vec3 s(0.5 + 0.7 * a, 0.5 + 0.7 * b, 0.5 + 0.7 * c);
        const Vec3 x = cell.to_cartesian(s);
        const Wrapped w = cell.wrap(x);
        const Vec3 sw = cell.to_fractional(w.position);
        for (int k = 0; k < 3; ++k) {
          EXPECT_GE(sw[k], 0.0);
          EXPECT_LT(sw[k], 1.0);
        }
        EXPECT_EQ(w.shift, Vec3i(a, b, c));
        EXPECT_LT((w.position + cell.image_offset(w.shift) - x).norm(), 1e-12);
      }
}

TEST(PeriodicCell, MinimumImageEveryNeighbourExact1e12) {
  const PeriodicCell cell(skewed_lattice());
  const Vec3 d(0.05, -0.03, 0.04);  // short separation
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) {
        // A point in the cell near the face/edge/corner (a, b, c); its partner lies across it.
        const Vec3 s(a == 0 ? 0.5 : (a > 0 ? 0.99 : 0.01), b == 0 ? 0.5 : (b > 0 ? 0.99 : 0.01),
                     c == 0 ? 0.5 : (c > 0 ? 0.99 : 0.01));
        const Vec3 xa = cell.to_cartesian(s);
        const Vec3 xb = cell.wrap(xa + d).position;
        const MinimumImage m = cell.minimum_image(xa, xb);
        EXPECT_LT((m.separation - d).norm(), 1e-12) << "image " << a << b << c;
        EXPECT_LT((cell.separation(xa, xb, m.shift) - d).norm(), 1e-12);
      }
}

TEST(PeriodicCell, AffineAndImageVelocityExact) {
  PeriodicCell cell(skewed_lattice());
  Mat3 l;
  l << -0.1, 0.02, 0.0,
       0.01, 0.05, 0.0,
       0.0, 0.0, 0.03;
  cell.set_velocity_gradient(l);
  const Vec3 x(0.3, 0.2, -0.1);
  EXPECT_LT((cell.affine_velocity(x) - l * x).norm(), 1e-15);
  const Vec3i n(1, -1, 1);
  EXPECT_LT((cell.image_velocity(n) - l * skewed_lattice() * Vec3(1, -1, 1)).norm(), 1e-14);
  // The image of x moves with the affine field at its own position: L (x + H n) = L x + L H n.
  EXPECT_LT((cell.affine_velocity(x + cell.image_offset(n)) - cell.affine_velocity(x) - cell.image_velocity(n)).norm(),
            1e-14);
  EXPECT_LT((cell.lattice_rate() - l * skewed_lattice()).norm(), 1e-14);
}

TEST(PeriodicCell, AdvanceFollowsExponentialWithinFirstOrder) {
  PeriodicCell cell = PeriodicCell::box(1.0, 1.0, 1.0);
  Mat3 l = Mat3::Zero();
  l(0, 0) = -0.5;
  l(1, 1) = 0.25;
  cell.set_velocity_gradient(l);
  const double dt = 1e-4;
  for (int k = 0; k < 10000; ++k) cell.advance(dt);  // t = 1
  EXPECT_NEAR(cell.lattice()(0, 0), std::exp(-0.5), 1e-4);
  EXPECT_NEAR(cell.lattice()(1, 1), std::exp(0.25), 1e-4);
  EXPECT_NEAR(cell.lattice()(2, 2), 1.0, 1e-15);
}
