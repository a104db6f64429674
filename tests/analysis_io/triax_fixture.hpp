// Builds small triax files (data_schema/triax.yaml, with the state and common kinds it
// extends) from crafted data, so the analysis programs can be run on known cases. The files
// pass io::open_checked(path, {"graintrace.triax"}); `omit` deletes one path afterwards to
// make a deliberately broken file.
#pragma once
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace graintrace::fixture {

/// One contact of a crafted snapshot.
struct FixtureContact {
  std::int64_t first = 0, second = 1;          ///< particle ids, first < second
  std::array<std::int32_t, 2> sub_sphere{};    ///< sub-sphere indices
  std::array<std::int32_t, 3> image{};         ///< branch = x_second + H n − x_first
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< unit, first to second
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< m
  double normal_force = 1.0;                   ///< N
};

/// One crafted snapshot.
struct FixtureSnapshot {
  std::string name;                            ///< "<k>a" or "<k>b"
  double strain = 0.0;                         ///< eps11
  std::int64_t step = 0;
  double time = 0.0;
  Eigen::Matrix3d cell = Eigen::Matrix3d::Identity();  ///< H, lattice vectors as columns
  Eigen::Matrix3d velocity_gradient = Eigen::Matrix3d::Zero();
  std::vector<std::int64_t> id;
  std::vector<double> radius;
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Quaterniond> orientation;  ///< identity when left empty
  std::vector<FixtureContact> contacts;
};

/// One journal row.
struct FixtureEvent {
  std::int64_t step = 0;
  double strain = 0.0;                         ///< eps11
  std::uint8_t kind = 0;                       ///< 0 created, 1 broken, 2 strong, 3 weak
  std::int64_t i = 0, j = 1;
  std::array<std::int32_t, 2> sub_sphere{};
  double normal_force = 1.0;
  std::array<std::int32_t, 2> contact_count{5, 5};  ///< just after the event
};

/// One contact touching at the start of loading.
struct FixtureInitial {
  std::int64_t i = 0, j = 1;
  std::array<std::int32_t, 2> sub_sphere{};
  double normal_force = 1.0;
  bool strong = false;
};

/// One /tracks/<k> group (data_schema/triax.yaml), S samples; [S, 2, ...] rows p then q.
struct FixtureTrack {
  std::array<std::int64_t, 2> particle_id{0, 1};
  std::array<double, 2> radius{1.0, 1.0};
  double created_strain = 0.0, ended_strain = 0.0;  ///< -eps11
  bool censored = false;
  std::vector<double> strain;                       ///< -eps11 per sample
  std::vector<std::array<Eigen::Vector3d, 2>> body_point, position, displacement_increment, rotation_increment;
  std::vector<std::array<Eigen::Quaterniond, 2>> orientation;
  std::vector<Eigen::Vector3d> normal;
  std::vector<double> contact_radius;
  std::vector<std::uint8_t> sliding;
};

/// One member sphere of a crafted shape, unit size: centre (x, y, z) and radius.
using FixtureMember = std::array<double, 4>;

/// The paper's octahedral 7-sphere cluster with Kuhn's members: central sphere `core` at the
/// origin, then satellites `satellite` at +-`offset` on x, y, z (member order +x, -x, +y, -y,
/// +z, -z, as geom::octahedral_cluster).
[[nodiscard]] std::vector<FixtureMember> octahedral_members(double core = 0.8, double satellite = 0.6,
                                                            double offset = 0.64);

/// A whole triax file.
struct TriaxFixture {
  std::size_t particles = 8;                   ///< ids 0..particles-1 in the final state
  /// When not empty, every particle is this shape (species 1, named "cluster"); else spheres.
  std::vector<FixtureMember> cluster;
  double box = 10.0;                           ///< reference cube edge, m
  double final_strain = -0.01;                 ///< eps11 of the final state
  std::vector<FixtureInitial> initial;
  std::vector<FixtureEvent> events;
  std::vector<FixtureSnapshot> snapshots;
  std::vector<FixtureTrack> tracks;            ///< written as /tracks when not empty
  std::string omit;                            ///< path deleted after writing ("" : none)
};

/// Writes `fixture` to `path`.
void write_triax(const std::filesystem::path& path, const TriaxFixture& fixture);

}  // namespace graintrace::fixture
