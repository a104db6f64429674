// Contact kinematics over one small step (paper, "Grain Motions", Eqs. 1–9, Table 1, Fig. 7).
// For a contact between particles p and q this file computes the relative motion of the
// centres (Eq. 2), of the material points at the contact (Eq. 1), the rolling (Eq. 6, with
// curvature tensors K = (I − n⊗n)/R of the touching spheres), the traversal of the contact
// across each surface t ds (Eqs. 7–8, and as measured from the contact points before and
// after), the affine ("ideal") motion L·l dt (Eq. 9) with its normal and tangential parts
// (Eq. 5), the ξ1–ξ2 frame of Fig. 2c and the temperate-zone latitude test. MotionStatistics
// accumulates, chunk by chunk, the Table 1 means and standard deviations of each motion
// divided by |du_ideal,t| and the ξ1 distributions and scatter of Fig. 7.
//
// Sphere clusters: a contact is between member spheres of two particles. The centres are the
// particles' centres of mass, so Eq. 2 is the particles' relative motion, r_p and r_q of
// Eq. 1 run from them to the contact point and Eq. 9's l = r_p − r_q is the branch between
// the particles' centres (not along n); the curvature of Eq. 6 is the touching member's.
// Eq. 1 is the relative motion of the material points at the contact whatever point of
// each body is taken as its centre, so du_rigid and du_roll are those of the two member
// spheres seen as bodies of their own (tests/analysis_io/test_kinematics.cpp checks this).
//
// Sign convention: n points outward from p (from p towards q); relative motions are those of
// q relative to p. See README.md for the sign of the rotation term in Eq. 6.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <cstddef>
#include <vector>

#include "graintrace/analysis/statistics.hpp"

namespace graintrace::analysis {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Normal part of v on unit n (Eq. 5₁), in the units of v.
[[nodiscard]] double normal_part(const Vec3& v, const Vec3& n);
/// Tangential part v − (v·n) n of v (Eq. 5₂), in the units of v.
[[nodiscard]] Vec3 tangential_part(const Vec3& v, const Vec3& n);

/// Curvature tensor of a sphere of `radius` (m) at a point with unit normal n, 1/m:
/// K = (I − n⊗n)/R; an infinite radius gives a plane (K = 0).
[[nodiscard]] Mat3 sphere_curvature(double radius, const Vec3& n);

/// Eq. 2: du_centers = du_q − du_p, m.
[[nodiscard]] Vec3 du_centers(const Vec3& du_p, const Vec3& du_q);
/// Eq. 1: du_rigid = du_centers + dθ_q × r_q − dθ_p × r_p, m; r from centre to contact.
[[nodiscard]] Vec3 du_rigid(const Vec3& du_centers, const Vec3& dtheta_p, const Vec3& dtheta_q,
                            const Vec3& r_p, const Vec3& r_q);

/// Sign of the rotation term of Eq. 6.
enum class RollingConvention {
  geometric,   ///< du_roll is the mean of the contact's traces over the two surfaces (default)
  as_printed,  ///< Eq. 6 exactly as printed, n outward from p (opposite rotation term)
};

/// Eq. 6: rolling of two rigid bodies,
/// du_roll = −(K_p + K_q)⁻¹·[(dθ_q − dθ_p) × (−n) + ½ (K_p − K_q)·du_rigid] (geometric),
/// the inverse taken in the tangent plane; m.
[[nodiscard]] Vec3 du_roll(const Mat3& curvature_p, const Mat3& curvature_q,
                           const Vec3& dtheta_p, const Vec3& dtheta_q, const Vec3& n,
                           const Vec3& du_rigid,
                           RollingConvention convention = RollingConvention::geometric);

/// One contact over one small step. Centres, contact points and normals are given at the
/// start and end of the step; Eqs. 1 and 6 use the mid-step contact geometry, Eq. 9 the
/// branch vector at the start (the positions the affine increment L·x dt is taken at).
struct ContactStep {
  Vec3 center_p = Vec3::Zero();        ///< centre of p at the start of the step, m
  Vec3 center_q = Vec3::Zero();        ///< centre of q at the start (as stored), m
  Vec3 image_shift = Vec3::Zero();     ///< H·k: q's image touching p is center_q + image_shift, m
  /// Radius of curvature of p's surface at the contact, m: a sphere's radius, or that of the
  /// member sphere of a cluster that touches (centres stay the particles' centres).
  double radius_p = 0.0;
  double radius_q = 0.0;               ///< the same for q, m
  Vec3 du_p = Vec3::Zero();            ///< centre displacement of p over the step, m
  Vec3 du_q = Vec3::Zero();            ///< centre displacement of q (primary copy), m
  /// du_p, du_q are fluctuations about the affine field (du − L·x dt) instead of totals.
  bool displacements_are_fluctuations = false;
  Vec3 dtheta_p = Vec3::Zero();        ///< rotation increment of p (axis × angle), rad
  Vec3 dtheta_q = Vec3::Zero();        ///< rotation increment of q, rad
  Vec3 contact_before = Vec3::Zero();  ///< contact point at the start, near p's centre, m
  Vec3 contact_after = Vec3::Zero();   ///< contact point at the end, near p's centre, m
  Vec3 normal_before = Vec3::UnitX();  ///< unit contact normal at the start, outward from p
  Vec3 normal_after = Vec3::UnitX();   ///< unit contact normal at the end, outward from p
  Mat3 velocity_gradient = Mat3::Zero();  ///< cell velocity gradient L, 1/s
  double dt = 0.0;                     ///< step duration, s
  RollingConvention rolling = RollingConvention::geometric;  ///< Eq. 6 sign convention
};

/// Every motion of one contact over one step, m unless marked.
struct ContactMotion {
  Vec3 normal = Vec3::UnitX();          ///< mid-step unit normal n, outward from p
  Vec3 r_p = Vec3::Zero();              ///< centre of p to contact point (mid-step), m
  Vec3 r_q = Vec3::Zero();              ///< centre of q's image to contact point, m
  Vec3 branch = Vec3::Zero();           ///< l = x_q − x_p = r_p − r_q at the start of the step, m
  Vec3 du_centers = Vec3::Zero();       ///< Eq. 2, including the image's affine drift
  Vec3 du_rigid = Vec3::Zero();         ///< Eq. 1
  Vec3 du_roll = Vec3::Zero();          ///< Eq. 6
  Vec3 migration_p = Vec3::Zero();      ///< t_p ds_p = du_roll + ½ du_rigid (Eq. 8)
  Vec3 migration_q = Vec3::Zero();      ///< t_q ds_q = du_roll − ½ du_rigid (Eq. 7)
  Vec3 measured_migration_p = Vec3::Zero();  ///< trace on p from contact points, tangential
  Vec3 measured_migration_q = Vec3::Zero();  ///< trace on q from contact points, tangential
  Vec3 du_ideal = Vec3::Zero();         ///< Eq. 9: L·l dt
  double du_ideal_n = 0.0;              ///< Eq. 9₂ normal part
  Vec3 du_ideal_t = Vec3::Zero();       ///< Eq. 9₂ tangential part
  double du_centers_n = 0.0;            ///< normal part of du_centers (Eq. 5)
  Vec3 du_centers_t = Vec3::Zero();     ///< tangential part of du_centers (Eq. 5)
  double du_rigid_n = 0.0;              ///< normal part of du_rigid (Eq. 5)
  Vec3 du_rigid_t = Vec3::Zero();       ///< tangential part of du_rigid (Eq. 5)
  Vec3 xi1 = Vec3::Zero();              ///< ξ1: unit du_ideal,t (zero if degenerate)
  Vec3 xi2 = Vec3::Zero();              ///< ξ2 = n × ξ1 (zero if degenerate)
  bool frame_valid = false;             ///< |du_ideal,t| was large enough for a frame
  double latitude_deg = 0.0;            ///< latitude of n from the x2–x3 equator, degrees
};

/// All motions of one contact over one step.
[[nodiscard]] ContactMotion contact_motion(const ContactStep& step);

/// Latitude of a unit normal from the x2–x3 equator towards the x1 poles, degrees in
/// [0, 90]: asin(|n1|) (Fig. 2b; north and south hemispheres alike).
[[nodiscard]] double latitude_deg(const Vec3& n);
/// Temperate zone of Figs. 7 and Table 1: lo <= latitude <= hi (degrees, inclusive).
[[nodiscard]] bool in_temperate_zone(const Vec3& n, double lo_deg = 20.0, double hi_deg = 70.0);

/// Settings of MotionStatistics.
struct MotionStatisticsOptions {
  double latitude_min_deg = 20.0;       ///< temperate zone, lower latitude, degrees
  double latitude_max_deg = 70.0;       ///< temperate zone, upper latitude, degrees
  bool temperate_filter = true;         ///< keep only temperate contacts
  double histogram_min = -50.0;         ///< ξ1 density range, lower (normalised)
  double histogram_max = 50.0;          ///< ξ1 density range, upper (normalised)
  std::size_t histogram_bins = 200;     ///< ξ1 density bins
  std::size_t max_scatter_points = 100000;  ///< (ξ1, ξ2) points of du_centers,t kept
};

/// The motions reported in Table 1, in its order, plus the measured migration.
enum class MotionKind : std::size_t {
  centers_t = 0,        ///< du_centers,t (Eq. 2, tangential)
  rigid_t = 1,          ///< du_rigid,t (Eq. 1, tangential)
  roll = 2,             ///< du_roll (Eq. 6)
  migration_p = 3,      ///< t_p ds_p (Eq. 8)
  measured_migration_p = 4,  ///< t_p ds_p from the contact points
};
inline constexpr std::size_t k_motion_kinds = 5;

/// Means and standard deviations of one motion's ξ components divided by |du_ideal,t|.
struct ComponentStats {
  RunningStats xi1;                     ///< ξ1 component / |du_ideal,t|
  RunningStats xi2;                     ///< ξ2 component / |du_ideal,t|
  /// sqrt(var ξ1 + var ξ2): spread of the normalised vector about its mean.
  [[nodiscard]] double vector_standard_deviation() const;
};

/// Streaming Table 1 / Fig. 7 statistics over many contacts (and many steps).
class MotionStatistics {
 public:
  explicit MotionStatistics(MotionStatisticsOptions options = {});
  /// Adds one contact; returns false if the temperate or degenerate-frame test drops it.
  bool add(const ContactMotion& motion);
  /// Folds another accumulator (same options) into this one, in call order.
  void merge(const MotionStatistics& other);
  /// Stats for one motion kind.
  [[nodiscard]] const ComponentStats& stats(MotionKind kind) const;
  /// ξ1 density histogram (counts; use density()) for one motion kind.
  [[nodiscard]] const Histogram& xi1_histogram(MotionKind kind) const;
  /// Normalised (ξ1, ξ2) of du_centers,t, first max_scatter_points contacts (Fig. 7a).
  [[nodiscard]] const std::vector<std::array<double, 2>>& scatter() const { return scatter_; }
  /// Contacts accepted.
  [[nodiscard]] std::size_t accepted() const { return accepted_; }
  /// Contacts dropped by the latitude test.
  [[nodiscard]] std::size_t outside_zone() const { return outside_zone_; }
  /// Contacts dropped because |du_ideal,t| gave no frame.
  [[nodiscard]] std::size_t degenerate() const { return degenerate_; }
  /// Options in force.
  [[nodiscard]] const MotionStatisticsOptions& options() const { return options_; }

 private:
  MotionStatisticsOptions options_;
  std::array<ComponentStats, k_motion_kinds> stats_{};
  std::vector<Histogram> histograms_;
  std::vector<std::array<double, 2>> scatter_;
  std::size_t accepted_ = 0;
  std::size_t outside_zone_ = 0;
  std::size_t degenerate_ = 0;
};

}  // namespace graintrace::analysis
