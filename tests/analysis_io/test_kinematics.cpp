// Kinematics over a crafted snapshot pair: sphere q rolls without slip around an equal,
// fixed sphere p by an angle phi about x3 (q turns by 2 phi: the coin-rotation result), in a
// cell compressed along x1. Exact answers, to first order in phi (phi = 1e-4, so the
// tolerances are ~1e-3 relative): du_centers = 2 phi (e3 x n), du_rigid = 0,
// du_roll = t_p ds_p = measured migration on p = phi (e3 x n). With n at latitude 45 deg in
// the x1-x2 plane and E = diag(-1e-4, 5e-5, 5e-5), du_ideal,t = 1.5e-4 (e3 x n), so xi1 =
// e3 x n and the normalised xi1 components are 4/3 (centers), 0 (rigid), 2/3 (roll).
// The same contact is built a second time across the periodic boundary (q's primary copy
// on the other side, contact point stored in another image).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "graintrace/analysis_io/triax_reader.hpp"
#include "graintrace/io/schema.hpp"
#include "run_program.hpp"
#include "triax_fixture.hpp"

using namespace graintrace;
using graintrace::fixture::run_program;
using graintrace::fixture::scratch;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr double k_phi = 1e-4;

Vec3 wrap(const Vec3& x, const Eigen::Matrix3d& cell) {
  const Vec3 s = cell.inverse() * x;
  return x - cell * s.array().floor().matrix();
}

fixture::TriaxFixture rolling_pair() {
  const Vec3 n = Vec3(1, 1, 0).normalized();
  const Eigen::AngleAxisd turn(k_phi, Vec3::UnitZ());
  const Vec3 n_after = turn * n;
  const Eigen::Matrix3d cell_a = 10 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d cell_b = Eigen::Vector3d(10 * (1 - 1e-4), 10 * (1 + 5e-5), 10 * (1 + 5e-5)).asDiagonal();
  fixture::TriaxFixture f;
  f.particles = 4;
  for (int k = 0; k < 2; ++k) {
    const bool after = k == 1;
    fixture::FixtureSnapshot s;
    s.name = after ? "0b" : "0a";
    s.strain = after ? std::log(1 - 1e-4) : 0.0;
    s.step = after ? 110 : 100;
    s.time = after ? 1.1 : 1.0;
    s.cell = after ? cell_b : cell_a;
    s.id = {0, 1, 2, 3};
    s.radius = {1, 1, 1, 1};
    const Vec3 m = after ? n_after : n;
    const Vec3 p_inside(5, 5, 5), p_edge(9.5, 2, 5);
    s.position = {p_inside, p_inside + 2 * m, p_edge, wrap(p_edge + 2 * m, s.cell)};
    const Eigen::Quaterniond spin(Eigen::AngleAxisd(after ? 2 * k_phi : 0.0, Vec3::UnitZ()));
    s.orientation = {Eigen::Quaterniond::Identity(), spin, Eigen::Quaterniond::Identity(), spin};
    fixture::FixtureContact inside{0, 1, {0, 0}, {0, 0, 0}, m, p_inside + m, 1.0};
    // Across the boundary: branch = x_3 + H (1, 0, 0) - x_2; point stored in q's image.
    fixture::FixtureContact edge{2, 3, {0, 0}, {1, 0, 0}, m, p_edge + m - s.cell.col(0), 1.0};
    s.contacts = {inside, edge};
    f.snapshots.push_back(s);
  }
  return f;
}

}  // namespace

TEST(PairContactSteps, PureRollingThroughPeriodicImage) {
  fixture::write_triax(scratch("rolling.h5"), rolling_pair());
  const io::File file = io::open_checked(scratch("rolling.h5").string(), {"graintrace.triax"});
  const auto pairs = analysis_io::snapshot_pairs(analysis_io::list_snapshots(file));
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].key, "0");
  const auto a = analysis_io::read_snapshot(file, "0a");
  const auto b = analysis_io::read_snapshot(file, "0b");
  const auto steps = analysis_io::pair_contact_steps(a, b, analysis_io::MemberRadii::read(file));
  ASSERT_EQ(steps.steps.size(), 2u);
  EXPECT_EQ(steps.unmatched, 0u);
  const Vec3 n = Vec3(1, 1, 0).normalized();
  const Vec3 t = Vec3::UnitZ().cross(n);
  for (const auto& step : steps.steps) {
    const auto m = analysis::contact_motion(step);
    const double tol = 1e-3 * k_phi;
    EXPECT_LT((m.du_centers - 2 * k_phi * t).norm(), tol);
    EXPECT_LT(m.du_rigid.norm(), tol);
    EXPECT_LT((m.du_roll - k_phi * t).norm(), tol);
    EXPECT_LT((m.migration_p - k_phi * t).norm(), tol);
    EXPECT_LT((m.measured_migration_p - k_phi * t).norm(), tol);
    ASSERT_TRUE(m.frame_valid);
    EXPECT_LT((m.xi1 - t).norm(), 1e-3);
    EXPECT_NEAR(m.du_ideal_t.norm(), 1.5e-4, 1e-3 * 1.5e-4);
    EXPECT_NEAR(m.latitude_deg, 45.0, 0.01);
  }
}

namespace {

// Two of the paper's octahedral clusters (Kuhn's members: central 0.8, satellites 0.6 at
// 0.64, unit size): q's central member (radius b = 0.8) rolls without slip on the +x
// satellite of the fixed cluster p (radius a = 0.6, centre 0.64 e1 from p's centre) by an
// angle phi about e3. Closed form (rigid bodies, first order in phi = 1e-4): q's centre (its
// central member's) turns by phi about the satellite's centre at distance a + b, q turns by
// phi (a + b) / b; du_centers = (a + b) phi t, du_rigid = 0, and the contact traces an arc
// a phi on each surface, so du_roll = t_p ds_p = a phi t (t = e3 x n). Eq. 6 with the
// particles' nominal radius (1) in place of the members' would give another roll; Eq. 9 uses
// the branch between the particles' centres, 0.64 e1 + (a + b) n, not along n.
constexpr double k_sat = 0.6, k_core = 0.8, k_offset = 0.64;

fixture::TriaxFixture rolling_clusters() {
  const Vec3 n = Vec3(1, 1, 0).normalized();
  const Vec3 n_after = Eigen::AngleAxisd(k_phi, Vec3::UnitZ()) * n;
  fixture::TriaxFixture f;
  f.particles = 2;
  f.cluster = fixture::octahedral_members(k_core, k_sat, k_offset);
  const Vec3 x_p(5, 5, 5);
  const Vec3 satellite = x_p + k_offset * Vec3::UnitX();
  for (int k = 0; k < 2; ++k) {
    const bool after = k == 1;
    fixture::FixtureSnapshot s;
    s.name = after ? "0b" : "0a";
    s.strain = after ? std::log(1 - 1e-4) : 0.0;
    s.step = after ? 110 : 100;
    s.time = after ? 1.1 : 1.0;
    s.cell = after ? Eigen::Matrix3d(Vec3(10 * (1 - 1e-4), 10 * (1 + 5e-5), 10 * (1 + 5e-5)).asDiagonal())
                   : Eigen::Matrix3d(10 * Eigen::Matrix3d::Identity());
    s.id = {0, 1};
    s.radius = {1, 1};
    const Vec3 m = after ? n_after : n;
    s.position = {x_p, satellite + (k_sat + k_core) * m};
    const double turn = after ? k_phi * (k_sat + k_core) / k_core : 0.0;
    s.orientation = {Eigen::Quaterniond::Identity(), Eigen::Quaterniond(Eigen::AngleAxisd(turn, Vec3::UnitZ()))};
    s.contacts = {fixture::FixtureContact{0, 1, {1, 0}, {0, 0, 0}, m, satellite + k_sat * m, 1.0}};
    f.snapshots.push_back(s);
  }
  return f;
}

}  // namespace

TEST(PairContactSteps, ClusterMembersRollOnEachOther) {
  fixture::write_triax(scratch("rolling_clusters.h5"), rolling_clusters());
  const io::File file = io::open_checked(scratch("rolling_clusters.h5").string(), {"graintrace.triax"});
  const auto members = analysis_io::MemberRadii::read(file);
  EXPECT_FALSE(members.spheres_only());
  EXPECT_EQ(members.unit(0, 1), k_sat);
  EXPECT_EQ(members.unit(1, 0), k_core);
  const auto a = analysis_io::read_snapshot(file, "0a");
  const auto b = analysis_io::read_snapshot(file, "0b");
  const auto steps = analysis_io::pair_contact_steps(a, b, members);
  ASSERT_EQ(steps.steps.size(), 1u);
  EXPECT_EQ(steps.steps[0].radius_p, k_sat);
  EXPECT_EQ(steps.steps[0].radius_q, k_core);
  const auto m = analysis::contact_motion(steps.steps[0]);
  const Vec3 n = Vec3(1, 1, 0).normalized();
  const Vec3 t = Vec3::UnitZ().cross(n);
  const double tol = 1e-3 * k_phi;  // first order in phi
  EXPECT_LT((m.du_centers - (k_sat + k_core) * k_phi * t).norm(), tol);
  EXPECT_LT(m.du_rigid.norm(), tol);
  EXPECT_LT((m.du_roll - k_sat * k_phi * t).norm(), tol);
  EXPECT_LT((m.migration_p - k_sat * k_phi * t).norm(), tol);
  EXPECT_LT((m.measured_migration_p - k_sat * k_phi * t).norm(), tol);
  const Vec3 branch = k_offset * Vec3::UnitX() + (k_sat + k_core) * n;
  EXPECT_LT((m.branch - branch).norm(), 1e-12);
  const Eigen::Matrix3d E = Vec3(-1e-4, 5e-5, 5e-5).asDiagonal();
  EXPECT_LT((m.du_ideal - E * branch).norm(), 1e-6 * (E * branch).norm());
  // A member index the shape lacks is refused, naming the dataset.
  try {
    (void)members.unit(0, 7);
    ADD_FAILURE() << "member 7 accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/shapes/sphere_offset"), std::string::npos) << e.what();
  }
}

TEST(GtKinematics, RunsOnClusterFiles) {
  fixture::write_triax(scratch("rolling_clusters_app.h5"), rolling_clusters());
  const auto r = run_program("gt-kinematics -i rolling_clusters_app.h5 -o kinematics_clusters.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File f = io::open_checked(scratch("kinematics_clusters.h5").string(), {"graintrace.kinematics"});
  EXPECT_EQ(f.root().read<std::int64_t>("pairs/accepted"), (std::vector<std::int64_t>{1}));
}

TEST(GtKinematics, PureRollingStatistics) {
  fixture::write_triax(scratch("rolling_app.h5"), rolling_pair());
  const auto r = run_program("gt-kinematics -i rolling_app.h5 -o kinematics.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File f = io::open_checked(scratch("kinematics.h5").string(), {"graintrace.kinematics"});
  const auto root = f.root();
  EXPECT_EQ(root.open_group("pairs").integer_attribute("count"), 1);
  EXPECT_EQ(root.read<std::int64_t>("pairs/accepted"), (std::vector<std::int64_t>{2}));
  EXPECT_EQ(root.read<std::uint8_t>("pairs/small_strain"), (std::vector<std::uint8_t>{1}));
  io::Shape shape;
  const auto mean = root.read<double>("pairs/mean", &shape);
  ASSERT_EQ(shape, (io::Shape{1, 5, 2}));
  const auto std_dev = root.read<double>("pairs/standard_deviation");
  const double expected_xi1[5] = {4.0 / 3, 0.0, 2.0 / 3, 2.0 / 3, 2.0 / 3};  // centers, rigid, roll, t_p ds_p, measured
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE(k);
    EXPECT_NEAR(mean[2 * k], expected_xi1[k], 2e-3);
    EXPECT_NEAR(mean[2 * k + 1], 0.0, 2e-3);
    EXPECT_NEAR(std_dev[2 * k], 0.0, 1e-6);  // the two contacts are the same motion
  }
  // The small-strain group is this one pair; the large one is empty.
  EXPECT_EQ(root.open_group("small_strains").integer_attribute("accepted"), 2);
  EXPECT_EQ(root.open_group("large_strains").integer_attribute("accepted"), 0);
  const auto small_mean = root.read<double>("small_strains/mean");
  EXPECT_NEAR(small_mean[0], 4.0 / 3, 2e-3);
  // Fig. 7a scatter: both contacts at (4/3, 0); Fig. 7b histogram holds both.
  const auto xi = root.read<double>("scatter/xi");
  ASSERT_EQ(xi.size(), 4u);
  EXPECT_NEAR(xi[0], 4.0 / 3, 2e-3);
  const auto counts = root.read<double>("pairs/xi1_counts", &shape);
  ASSERT_EQ(shape, (io::Shape{1, 5, 200}));
  double total = 0;
  for (std::size_t k = 0; k < 200; ++k) total += counts[k];
  EXPECT_EQ(total, 2.0);
}

namespace {

// A tracked contact (triax /tracks/0): q (radius R) rolls without slip around the fixed,
// equal sphere p from phi = 0.3 to 0.5 rad about x3 in 20 samples, turning by 2 dphi per
// sample (coin rotation). The contact point then moves along a great circle of each body
// frame: the unfolded path length on either particle is R * 0.2 exactly (up to the chords,
// 4e-6 relative), the roll summed along the mean direction is the net chord 2 R sin(0.1),
// and there is no slip.
constexpr double k_track_radius = 0.5;
constexpr double k_phi0 = 0.3, k_dphi = 0.01;
constexpr std::size_t k_segments = 20;

fixture::TriaxFixture tracked_rolling() {
  fixture::TriaxFixture f = rolling_pair();
  fixture::FixtureTrack t;
  t.particle_id = {0, 1};
  t.radius = {k_track_radius, k_track_radius};
  t.created_strain = 0.01;
  t.ended_strain = 0.01 + 1e-3 * k_segments;
  const Vec3 centre_p(5, 5, 5);
  auto n_at = [](double phi) { return Vec3(std::cos(phi), std::sin(phi), 0); };
  for (std::size_t s = 0; s <= k_segments; ++s) {
    const double phi = k_phi0 + k_dphi * static_cast<double>(s);
    const Eigen::Quaterniond q_p = Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond q_q(Eigen::AngleAxisd(2 * (phi - k_phi0), Vec3::UnitZ()));
    const Vec3 n = n_at(phi);
    const Vec3 centre_q = centre_p + 2 * k_track_radius * n;
    const Vec3 point = centre_p + k_track_radius * n;
    t.strain.push_back(0.01 + 1e-3 * static_cast<double>(s));
    t.position.push_back({centre_p, centre_q});
    t.orientation.push_back({q_p, q_q});
    t.body_point.push_back({q_p.conjugate() * (point - centre_p), q_q.conjugate() * (point - centre_q)});
    t.normal.push_back(n);
    t.contact_radius.push_back(0.01 + 1e-4 * static_cast<double>(s));
    t.sliding.push_back(s % 5 == 0 ? 1 : 0);
    const Vec3 du_q = s == 0 ? Vec3::Zero() : Vec3(2 * k_track_radius * (n - n_at(phi - k_dphi)));
    const Vec3 dtheta_q = s == 0 ? Vec3::Zero() : Vec3(0, 0, 2 * k_dphi);
    t.displacement_increment.push_back({Vec3::Zero(), du_q});
    t.rotation_increment.push_back({Vec3::Zero(), dtheta_q});
  }
  f.tracks.push_back(t);
  return f;
}

}  // namespace

TEST(GtKinematics, TrackOfPureRollingHasArcLengthPathAndNoSlip) {
  fixture::write_triax(scratch("tracked.h5"), tracked_rolling());
  const auto r = run_program("gt-kinematics -i tracked.h5 -o tracked_kinematics.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File f = io::open_checked(scratch("tracked_kinematics.h5").string(), {"graintrace.kinematics"});
  const auto root = f.root();
  ASSERT_TRUE(root.has("tracks/0"));
  EXPECT_EQ(root.open_group("tracks").integer_attribute("count"), 1);
  const io::Group g = root.open_group("tracks/0");
  const std::size_t n = k_segments + 1;
  io::Shape shape;
  const auto length = g.read<double>("path_length", &shape);
  ASSERT_EQ(shape, (io::Shape{n, 2}));
  const double arc = k_track_radius * k_dphi * static_cast<double>(k_segments);
  const double chord = 2 * k_track_radius * std::sin(0.5 * k_dphi * static_cast<double>(k_segments));
  EXPECT_EQ(length[0], 0.0);
  EXPECT_NEAR(length[2 * k_segments], arc, 1e-5 * arc);      // on p
  EXPECT_NEAR(length[2 * k_segments + 1], arc, 1e-5 * arc);  // on q
  EXPECT_GT(length[2 * k_segments], chord + 1e-4 * arc);     // unfolded, not the net chord
  const auto normalized = g.read<double>("normalized_path_length");
  EXPECT_NEAR(normalized[2 * k_segments], arc / k_track_radius, 1e-5);
  const auto elapsed = g.read<double>("elapsed_strain");
  EXPECT_NEAR(elapsed.back(), 1e-3 * k_segments, 1e-12);
  // Path on p's surface: the equator (latitude 0) from longitude 0.3 rad to 0.5 rad.
  const auto lat = g.read<double>("latitude");
  const auto lon = g.read<double>("longitude");
  EXPECT_NEAR(lat[2 * k_segments], 0.0, 1e-9);
  EXPECT_NEAR(lon[0], k_phi0 * 180 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(lon[2 * k_segments], (k_phi0 + 0.2) * 180 / std::numbers::pi, 1e-9);
  // Slip segments follow the sliding flag of their end sample; sample 0 has no segment.
  const auto sliding = g.read<std::uint8_t>("sliding");
  ASSERT_EQ(sliding.size(), n);
  EXPECT_EQ(sliding[0], 0);
  for (std::size_t s = 1; s < n; ++s) EXPECT_EQ(sliding[s], s % 5 == 0 ? 1 : 0) << s;
  // Pure rolling: roll along the mean direction sums to the net chord, slip to zero.
  const auto roll = g.read<double>("cumulative_roll_along");
  const auto slip = g.read<double>("cumulative_slip_along");
  EXPECT_NEAR(roll.back(), chord, 1e-3 * chord);
  EXPECT_NEAR(slip.back(), 0.0, 1e-3 * chord);
  const auto mean_dir = g.real_list_attribute("mean_direction");
  ASSERT_EQ(mean_dir.size(), 3u);
  const double mid = k_phi0 + 0.1;
  EXPECT_NEAR(mean_dir[0], -std::sin(mid), 1e-3);
  EXPECT_NEAR(mean_dir[1], std::cos(mid), 1e-3);
  // A file without /tracks writes none.
  fixture::write_triax(scratch("untracked.h5"), rolling_pair());
  ASSERT_EQ(run_program("gt-kinematics -i untracked.h5 -o untracked_kinematics.h5").exit_code, 0);
  const io::File u = io::open_checked(scratch("untracked_kinematics.h5").string(), {"graintrace.kinematics"});
  EXPECT_FALSE(u.root().has("tracks"));
}

// Issue 8 §4: pairs are classed by their midpoint strain (a pair scheduled at 0.01 % that
// lands 4e-9 past it is a large-strain pair, as the one scheduled just below it is small),
// and the first increment from rest (midpoint below transient_strain) is analysed but not
// pooled. The same crafted pair is relabelled with three strain windows (the motions, from
// positions, are the same; only the classification reads the strains).
TEST(GtKinematics, PairsAreClassedByMidpointAndTheStartUpTransientIsNotPooled) {
  const fixture::TriaxFixture one = rolling_pair();
  fixture::TriaxFixture f = one;
  f.snapshots.clear();
  const double windows[3][2] = {{0.0, 1e-5}, {2.5e-5, 3.5e-5}, {1e-4 + 4e-9, 1.1e-4 + 4e-9}};
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side) {
      fixture::FixtureSnapshot s = one.snapshots[static_cast<std::size_t>(side)];
      s.name = std::to_string(k) + (side == 0 ? "a" : "b");
      s.strain = -windows[k][side];
      s.step += 1000 * k;
      f.snapshots.push_back(s);
    }
  fixture::write_triax(scratch("classed.h5"), f);
  const auto r = run_program("gt-kinematics -i classed.h5 -o classed_k.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::File file = io::open_checked(scratch("classed_k.h5").string(), {"graintrace.kinematics"});
  const auto root = file.root();
  EXPECT_EQ(root.read<std::uint8_t>("pairs/small_strain"), (std::vector<std::uint8_t>{1, 1, 0}));
  EXPECT_EQ(root.read<std::uint8_t>("pairs/pooled"), (std::vector<std::uint8_t>{0, 1, 1}));
  EXPECT_EQ(root.open_group("small_strains").integer_attribute("pairs"), 1);
  EXPECT_EQ(root.open_group("large_strains").integer_attribute("pairs"), 1);
  EXPECT_EQ(root.open_group("small_strains").integer_attribute("accepted"), 2);
}
