// Shapes and mass properties. Source: solid sphere m = (4/3) pi r^3 rho, I = (2/5) m r^2
// (exact, tolerance 1e-14 relative).
#include <graintrace/core/error.hpp>
#include <graintrace/geom/shape.hpp>

#include <gtest/gtest.h>

#include <numbers>

using namespace graintrace::geom;

TEST(Shape, SphereMassAndInertiaClosedForm) {
  const double r = 0.0825e-3;
  const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * 2650.0;
  EXPECT_NEAR(sphere_mass(r), m, 1e-14 * m);
  EXPECT_NEAR(sphere_inertia(r), 0.4 * m * r * r, 1e-14 * 0.4 * m * r * r);
  const MassProperties mp = mass_properties(sphere_shape(), r);
  EXPECT_NEAR(mp.mass, m, 1e-14 * m);
  EXPECT_NEAR(mp.inertia[2], 0.4 * m * r * r, 1e-14 * 0.4 * m * r * r);
}

TEST(Shape, TableHoldsSphereAndAcceptsClusters) {
  ShapeTable table;
  EXPECT_TRUE(table.spheres_only());
  EXPECT_EQ(table.find("sphere"), 0);
  Shape cluster{"cluster7", {{Vec3::Zero(), 1.0}}};
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      Vec3 c = Vec3::Zero();
      c[a] = 0.8 * s;
      cluster.spheres.push_back({c, 0.5});
    }
  EXPECT_EQ(table.add(cluster), 1);
  EXPECT_EQ(table[1].spheres.size(), 7u);
  EXPECT_FALSE(table.spheres_only());
  EXPECT_THROW((void)mass_properties(table[1], 1e-4), graintrace::Error);
}
