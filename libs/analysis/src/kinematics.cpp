// Implementation of the contact kinematics (kinematics.hpp): Eqs. 1, 2, 5–9 at the mid-step
// geometry, the ξ1–ξ2 frame, the latitude test and the Table 1 / Fig. 7 accumulators.
#include "graintrace/analysis/kinematics.hpp"

#include <cmath>
#include <numbers>

#include "graintrace/core/error.hpp"

namespace graintrace::analysis {

double normal_part(const Vec3& v, const Vec3& n) { return v.dot(n); }

Vec3 tangential_part(const Vec3& v, const Vec3& n) { return v - v.dot(n) * n; }

Mat3 sphere_curvature(double radius, const Vec3& n) {
  if (!(radius > 0.0)) throw bad_input("kinematics: sphere radius must be positive");
  if (std::isinf(radius)) return Mat3::Zero();
  return (Mat3::Identity() - n * n.transpose()) / radius;
}

Vec3 du_centers(const Vec3& du_p, const Vec3& du_q) { return du_q - du_p; }

Vec3 du_rigid(const Vec3& du_centers, const Vec3& dtheta_p, const Vec3& dtheta_q,
              const Vec3& r_p, const Vec3& r_q) {
  return du_centers + dtheta_q.cross(r_q) - dtheta_p.cross(r_p);  // Eq. 1
}

Vec3 du_roll(const Mat3& curvature_p, const Mat3& curvature_q, const Vec3& dtheta_p,
             const Vec3& dtheta_q, const Vec3& n, const Vec3& du_rigid,
             RollingConvention convention) {
  // (K_p + K_q)⁻¹ restricted to the tangent plane: invert P (K_p + K_q) P + n⊗n, project.
  const Mat3 projector = Mat3::Identity() - n * n.transpose();
  const Mat3 sum = projector * (curvature_p + curvature_q) * projector + n * n.transpose();
  const Mat3 inverse = projector * sum.inverse() * projector;
  const Vec3 rotation_normal = convention == RollingConvention::geometric ? Vec3(-n) : n;
  const Vec3 bracket = (dtheta_q - dtheta_p).cross(rotation_normal) +
                       0.5 * (curvature_p - curvature_q) * du_rigid;
  return -(inverse * bracket);  // Eq. 6
}

double latitude_deg(const Vec3& n) {
  const double s = std::min(1.0, std::abs(n.x()) / n.norm());
  return std::asin(s) * 180.0 / std::numbers::pi;
}

bool in_temperate_zone(const Vec3& n, double lo_deg, double hi_deg) {
  const double lat = latitude_deg(n);
  return lat >= lo_deg && lat <= hi_deg;
}

ContactMotion contact_motion(const ContactStep& s) {
  if (!(s.radius_p > 0.0) || !(s.radius_q > 0.0)) {
    throw bad_input("kinematics: contact radii must be positive");
  }
  const Mat3& L = s.velocity_gradient;
  const Vec3 xq0 = s.center_q + s.image_shift;
  Vec3 du_p = s.du_p;
  Vec3 du_q = s.du_q;
  if (s.displacements_are_fluctuations) {
    du_p += L * s.center_p * s.dt;
    du_q += L * xq0 * s.dt;  // the image drifts with the affine field at its own position
  } else {
    du_q += L * s.image_shift * s.dt;  // d(H k) = L H k dt
  }

  ContactMotion m;
  const Vec3 n_sum = s.normal_before.normalized() + s.normal_after.normalized();
  if (!(n_sum.norm() > 0.0)) throw bad_input("kinematics: contact normals before/after cancel");
  const Vec3 n = n_sum.normalized();
  const Vec3 xp_mid = s.center_p + 0.5 * du_p;
  const Vec3 xq_mid = xq0 + 0.5 * du_q;
  const Vec3 c_mid = 0.5 * (s.contact_before + s.contact_after);
  m.normal = n;
  m.r_p = c_mid - xp_mid;
  m.r_q = c_mid - xq_mid;
  m.branch = xq0 - s.center_p;  // start of step: an affine step then gives du_centers = du_ideal

  m.du_centers = du_centers(du_p, du_q);                                      // Eq. 2
  m.du_rigid = du_rigid(m.du_centers, s.dtheta_p, s.dtheta_q, m.r_p, m.r_q);  // Eq. 1
  m.du_roll = du_roll(sphere_curvature(s.radius_p, n), sphere_curvature(s.radius_q, n),
                      s.dtheta_p, s.dtheta_q, n, m.du_rigid, s.rolling);     // Eq. 6
  m.du_rigid_n = normal_part(m.du_rigid, n);
  m.du_rigid_t = tangential_part(m.du_rigid, n);
  m.du_centers_n = normal_part(m.du_centers, n);
  m.du_centers_t = tangential_part(m.du_centers, n);
  m.migration_p = m.du_roll + 0.5 * m.du_rigid_t;  // Eq. 8 (traces lie in the tangent plane)
  m.migration_q = m.du_roll - 0.5 * m.du_rigid_t;  // Eq. 7: t_p ds_p − t_q ds_q = du_rigid,t

  // Trace of the contact over each body: its move relative to the centre, less the body's
  // own rotation of the material point under it (first order in the step).
  const Vec3 dc = s.contact_after - s.contact_before;
  m.measured_migration_p = tangential_part(dc - du_p - s.dtheta_p.cross(m.r_p), n);
  m.measured_migration_q = tangential_part(dc - du_q - s.dtheta_q.cross(m.r_q), n);

  m.du_ideal = L * m.branch * s.dt;  // Eq. 9: L·(r_p − r_q) dt, r_p − r_q = l
  m.du_ideal_n = normal_part(m.du_ideal, n);
  m.du_ideal_t = tangential_part(m.du_ideal, n);
  const double mag = m.du_ideal_t.norm();
  const double scale = m.du_ideal.norm();
  m.frame_valid = mag > 0.0 && mag > 1e-12 * scale;
  if (m.frame_valid) {
    m.xi1 = m.du_ideal_t / mag;
    m.xi2 = n.cross(m.xi1);
  }
  m.latitude_deg = latitude_deg(n);
  return m;
}

double ComponentStats::vector_standard_deviation() const {
  return std::sqrt(xi1.variance() + xi2.variance());
}

MotionStatistics::MotionStatistics(MotionStatisticsOptions options) : options_(options) {
  for (std::size_t k = 0; k < k_motion_kinds; ++k) {
    histograms_.push_back(
        Histogram::linear(options_.histogram_min, options_.histogram_max, options_.histogram_bins));
  }
}

bool MotionStatistics::add(const ContactMotion& m) {
  if (options_.temperate_filter &&
      !(m.latitude_deg >= options_.latitude_min_deg && m.latitude_deg <= options_.latitude_max_deg)) {
    ++outside_zone_;
    return false;
  }
  if (!m.frame_valid) {
    ++degenerate_;
    return false;
  }
  const double mag = m.du_ideal_t.norm();
  const std::array<Vec3, k_motion_kinds> vectors = {
      m.du_centers_t, m.du_rigid_t, m.du_roll, m.migration_p, m.measured_migration_p};
  for (std::size_t k = 0; k < k_motion_kinds; ++k) {
    const double a = vectors[k].dot(m.xi1) / mag;
    const double b = vectors[k].dot(m.xi2) / mag;
    stats_[k].xi1.add(a);
    stats_[k].xi2.add(b);
    histograms_[k].add(a);
    if (k == 0 && scatter_.size() < options_.max_scatter_points) scatter_.push_back({a, b});
  }
  ++accepted_;
  return true;
}

void MotionStatistics::merge(const MotionStatistics& other) {
  for (std::size_t k = 0; k < k_motion_kinds; ++k) {
    stats_[k].xi1.merge(other.stats_[k].xi1);
    stats_[k].xi2.merge(other.stats_[k].xi2);
    histograms_[k].merge(other.histograms_[k]);
  }
  for (const auto& p : other.scatter_) {
    if (scatter_.size() >= options_.max_scatter_points) break;
    scatter_.push_back(p);
  }
  accepted_ += other.accepted_;
  outside_zone_ += other.outside_zone_;
  degenerate_ += other.degenerate_;
}

const ComponentStats& MotionStatistics::stats(MotionKind kind) const {
  return stats_[static_cast<std::size_t>(kind)];
}

const Histogram& MotionStatistics::xi1_histogram(MotionKind kind) const {
  return histograms_[static_cast<std::size_t>(kind)];
}

}  // namespace graintrace::analysis
