// gt-graph on a 4x4x4 simple cubic lattice in a periodic cube (spacing 1, every particle
// touching its 6 neighbours, some through the periodic images) moved affinely from 0a to 0b:
// chi = 1 exactly at every distance (Eq. 10 with du' = 0), 192 pairs at distance 1, none
// beyond 6 (the farthest node is 2 + 2 + 2 hops away); force chains: the 32 antipodal pairs
// are the candidates at distance 6, ceil(10 % of 32) = 4 are dominant, and identical forces
// in 0b give rho = 1.
#include <gtest/gtest.h>

#include <cmath>

#include "graintrace/io/schema.hpp"
#include "run_program.hpp"
#include "triax_fixture.hpp"

using namespace graintrace;
using graintrace::fixture::run_program;
using graintrace::fixture::scratch;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr int k_side = 4;

fixture::FixtureSnapshot lattice(const std::string& name, const Eigen::Matrix3d& deformation, double strain,
                                 std::int64_t step, bool reverse_forces) {
  fixture::FixtureSnapshot s;
  s.name = name;
  s.strain = strain;
  s.step = step;
  s.time = static_cast<double>(step);
  s.cell = deformation * (k_side * Eigen::Matrix3d::Identity());
  auto id_of = [](int i, int j, int k) {
    return static_cast<std::int64_t>(((i + k_side) % k_side) + k_side * ((j + k_side) % k_side) +
                                     k_side * k_side * ((k + k_side) % k_side));
  };
  for (int k = 0; k < k_side; ++k)
    for (int j = 0; j < k_side; ++j)
      for (int i = 0; i < k_side; ++i) {
        s.id.push_back(id_of(i, j, k));
        s.radius.push_back(0.5);
        s.position.push_back(deformation * Vec3(i + 0.5, j + 0.5, k + 0.5));
      }
  const Eigen::Matrix3d inverse = s.cell.inverse();
  int edge = 0;
  for (int k = 0; k < k_side; ++k)
    for (int j = 0; j < k_side; ++j)
      for (int i = 0; i < k_side; ++i)
        for (int axis = 0; axis < 3; ++axis) {
          const int di = axis == 0, dj = axis == 1, dk = axis == 2;
          std::int64_t u = id_of(i, j, k), v = id_of(i + di, j + dj, k + dk);
          Vec3 branch = deformation * Vec3(di, dj, dk);
          if (u > v) {
            std::swap(u, v);
            branch = -branch;
          }
          const Vec3& xu = s.position[static_cast<std::size_t>(u)];
          const Vec3& xv = s.position[static_cast<std::size_t>(v)];
          const Vec3 image = (inverse * (xu + branch - xv)).array().round().matrix();
          const double force = 1.0 + ((7 * edge + 3) % 11);
          fixture::FixtureContact c;
          c.first = u;
          c.second = v;
          c.image = {static_cast<int>(image.x()), static_cast<int>(image.y()), static_cast<int>(image.z())};
          c.normal = branch.normalized();
          c.point = xu + 0.5 * branch;
          c.normal_force = reverse_forces ? 13.0 - force : force;
          s.contacts.push_back(c);
          ++edge;
        }
  return s;
}

fixture::TriaxFixture lattice_file() {
  fixture::TriaxFixture f;
  f.particles = k_side * k_side * k_side;
  f.box = k_side;
  const Eigen::Matrix3d deformed = Eigen::Vector3d(1 - 1e-4, 1 + 5e-5, 1 + 5e-5).asDiagonal();
  f.snapshots = {lattice("0a", Eigen::Matrix3d::Identity(), 0.0, 100, false),
                 lattice("0b", deformed, std::log(1 - 1e-4), 110, false),
                 lattice("1a", deformed, -0.02, 200, true)};
  return f;
}

}  // namespace

TEST(GtGraph, AffineLatticeGivesChiOne) {
  fixture::write_triax(scratch("lattice.h5"), lattice_file());
  const auto r = run_program("gt-graph -i lattice.h5 -o graph.h5 --set chain_reference=0a --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File f = io::open_checked(scratch("graph.h5").string(), {"graintrace.graph"});
  const auto root = f.root();
  // Defaults chi_strains [2.5e-5, 0.06] both pick the only pair, 0a/0b, once.
  EXPECT_EQ(root.read_strings("chi/snapshot"), (std::vector<std::string>{"0a"}));
  EXPECT_EQ(root.read<std::int64_t>("chi/rattlers"), (std::vector<std::int64_t>{0}));
  const auto count = root.read<std::int64_t>("chi/count");
  const auto mean = root.read<double>("chi/mean");
  const auto std_dev = root.read<double>("chi/standard_deviation");
  ASSERT_EQ(count.size(), 8u);
  EXPECT_EQ(count[0], 192);
  for (int d = 0; d < 6; ++d) {
    SCOPED_TRACE(d + 1);
    EXPECT_GT(count[d], 0);
    EXPECT_NEAR(mean[d], 1.0, 1e-9);
    EXPECT_NEAR(std_dev[d], 0.0, 1e-9);
  }
  EXPECT_EQ(count[6], 0);
  EXPECT_EQ(count[7], 0);
  // Force chains at 0a: 4 dominant of 32; 0b (same forces) rho = 1; 1a (reversed order) differs.
  EXPECT_EQ(root.open_group("force_chains").string_attribute("reference"), "0a");
  EXPECT_EQ(root.read<std::int64_t>("force_chains/reference_p").size(), 4u);
  const auto intensity = root.read<double>("force_chains/reference_intensity");
  for (std::size_t k = 1; k < intensity.size(); ++k) EXPECT_GE(intensity[k - 1], intensity[k]);
  EXPECT_EQ(root.read_strings("force_chains/snapshot"), (std::vector<std::string>{"0b", "1a"}));
  const auto rho = root.read<double>("force_chains/rho");
  EXPECT_NEAR(rho[0], 1.0, 1e-12);
  EXPECT_LT(rho[1], 1.0);
  const auto elapsed = root.read<double>("force_chains/elapsed_strain");
  EXPECT_NEAR(elapsed[1], 0.02, 1e-12);
  // Cell size (graph.yaml version 2): branch 1, half width 2, so distances >= 3 are flagged;
  // the 4-periodic rows reach both images of the node 2 sites away (distance 2 onwards).
  EXPECT_EQ(root.read<double>("chi/mean_branch_length"), (std::vector<double>{1.0}));
  EXPECT_EQ(root.read<double>("chi/half_cell_width"), (std::vector<double>{2.0}));
  EXPECT_EQ(root.read<std::uint8_t>("chi/cell_limited"), (std::vector<std::uint8_t>{0, 0, 1, 1, 1, 1, 1, 1}));
  const auto multiple = root.read<std::int64_t>("chi/multiple_images");
  EXPECT_EQ(multiple[0], 0);
  EXPECT_GT(multiple[1], 0);
}

// Issue 8 §5: /force_chains@reference_strain was eps11 (negative) while journal.h5 gives
// /strong@reference_strain as s = -eps11. Both are s now: the reference 1a at eps11 = -0.02
// reads 0.02 (exact).
TEST(GtGraph, ReferenceStrainIsCompressionPositive) {
  fixture::write_triax(scratch("lattice_ref.h5"), lattice_file());
  const auto r = run_program("gt-graph -i lattice_ref.h5 -o graph_ref.h5 --set chain_reference=1a");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File f = io::open_checked(scratch("graph_ref.h5").string(), {"graintrace.graph"});
  EXPECT_EQ(f.root().open_group("force_chains").real_attribute("reference_strain"), 0.02);
}
