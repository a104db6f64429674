// Quasi-static diagnostics and the peak friction angle from /series (loading.hpp).
#include "graintrace/report/loading.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace graintrace::report {

namespace {

template <std::size_t N>
std::vector<std::array<double, N>> rows(const std::vector<double>& flat) {
  std::vector<std::array<double, N>> out(flat.size() / N);
  for (std::size_t k = 0; k < out.size(); ++k)
    for (std::size_t c = 0; c < N; ++c) out[k][c] = flat[N * k + c];
  return out;
}

void consider(Extremum& e, double value, double axial, std::size_t index) {
  if (std::isnan(value)) return;
  if (std::isnan(e.value) || value > e.value) e = {value, axial, index};
}

}  // namespace

LoadingSeries read_series(const io::Group& root) {
  const io::Group g = root.open_group("series");
  LoadingSeries s;
  s.step = g.read<std::int64_t>("step");
  s.time = g.read<double>("time");
  s.strain = rows<3>(g.read<double>("strain"));
  s.stress = rows<6>(g.read<double>("stress"));
  s.pressure = g.read<double>("pressure");
  s.deviator_stress = g.read<double>("deviator_stress");
  s.void_ratio = g.read<double>("void_ratio");
  s.coordination = g.read<double>("coordination");
  s.contact_count = g.read<std::int64_t>("contact_count");
  const auto kinetic = rows<2>(g.read<double>("kinetic_energy"));
  for (const auto& k : kinetic) s.kinetic_energy.push_back(k[0] + k[1]);
  s.elastic_energy = g.read<double>("elastic_energy");
  s.friction_work = g.read<double>("friction_work");
  s.unbalanced_force_ratio = g.read<double>("unbalanced_force_ratio");
  s.inertial_number = g.read<double>("inertial_number");
  return s;
}

QuasiStatic quasi_static(const LoadingSeries& s, double window) {
  QuasiStatic out;
  out.window = window;
  const std::size_t n = s.size();
  double unbalanced_sum = 0;
  std::size_t unbalanced_count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    consider(out.inertial_number, s.inertial_number[k], s.axial(k), k);
    if (s.elastic_energy[k] > 0) consider(out.kinetic_over_elastic, s.kinetic_energy[k] / s.elastic_energy[k], s.axial(k), k);
    if (std::isfinite(s.unbalanced_force_ratio[k])) {
      unbalanced_sum += s.unbalanced_force_ratio[k];
      ++unbalanced_count;
      consider(out.unbalanced_max, s.unbalanced_force_ratio[k], s.axial(k), k);
    }
  }
  if (unbalanced_count > 0) out.unbalanced_mean = unbalanced_sum / static_cast<double>(unbalanced_count);
  if (n < 2) return out;
  // Loading coordinate u: accumulated |ds|, monotone even if the strain path reverses.
  std::vector<double> u(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) u[k] = u[k - 1] + std::abs(s.axial(k) - s.axial(k - 1));
  auto work_at = [&](double target) {  // cumulative friction work at u = target
    const auto it = std::lower_bound(u.begin(), u.end(), target);
    if (it == u.begin()) return s.friction_work.front();
    if (it == u.end()) return s.friction_work.back();
    const std::size_t b = static_cast<std::size_t>(it - u.begin()), a = b - 1;
    const double span = u[b] - u[a];
    const double f = span > 0 ? (target - u[a]) / span : 1.0;
    return s.friction_work[a] + f * (s.friction_work[b] - s.friction_work[a]);
  };
  auto ratio = [](double kinetic, double work) {
    if (work > 0) return kinetic / work;
    return kinetic > 0 ? std::numeric_limits<double>::infinity() : k_nan;
  };
  const double total = u.back() - u.front();
  if (total < window) {
    out.window_scaled = true;
    const double kinetic = *std::max_element(s.kinetic_energy.begin(), s.kinetic_energy.end());
    const double work = total > 0 ? (s.friction_work.back() - s.friction_work.front()) * window / total : 0.0;
    out.kinetic_over_friction_window = {ratio(kinetic, work), s.axial(n - 1), n - 1};
    return out;
  }
  std::size_t first = 0;  // first sample inside the current window
  for (std::size_t t = 0; t < n; ++t) {
    if (u[t] < u.front() + window) continue;
    while (u[first] < u[t] - window) ++first;
    double kinetic = 0;
    for (std::size_t k = first; k <= t; ++k) kinetic = std::max(kinetic, s.kinetic_energy[k]);
    consider(out.kinetic_over_friction_window, ratio(kinetic, s.friction_work[t] - work_at(u[t] - window)), s.axial(t), t);
  }
  return out;
}

double friction_angle_deg(const std::array<double, 6>& v) {
  Eigen::Matrix3d sigma;
  sigma << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(sigma, Eigen::EigenvaluesOnly);
  const double s3 = solver.eigenvalues()(0), s1 = solver.eigenvalues()(2);
  if (!(s1 + s3 > 0)) return k_nan;
  return std::asin(std::clamp((s1 - s3) / (s1 + s3), -1.0, 1.0)) * 180.0 / M_PI;
}

PeakFriction peak_friction(const LoadingSeries& s) {
  PeakFriction peak;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double phi = friction_angle_deg(s.stress[k]);
    if (std::isnan(phi) || (!std::isnan(peak.angle_deg) && phi <= peak.angle_deg)) continue;
    const auto& v = s.stress[k];
    Eigen::Matrix3d sigma;
    sigma << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(sigma, Eigen::EigenvaluesOnly);
    peak.angle_deg = phi;
    peak.axial = s.axial(k);
    peak.stress_ratio = s.pressure[k] != 0 ? s.deviator_stress[k] / s.pressure[k] : k_nan;
    peak.sigma1 = solver.eigenvalues()(2);
    peak.sigma3 = solver.eigenvalues()(0);
    peak.index = k;
  }
  return peak;
}

QuasiStatic write_quasi_static(const io::Group& root, const Params& params, double pressure_error_rms,
                               double pressure_error_max, double servo_work) {
  const QuasiStatic q = quasi_static(read_series(root), params.real("strain_window"));
  const double bounds[] = {params.real("bound_inertial_number"), params.real("bound_kinetic_over_elastic"),
                           params.real("bound_kinetic_over_friction_work"), params.real("bound_unbalanced_force_ratio")};
  const double measures[] = {q.inertial_number.value, q.kinetic_over_elastic.value, q.kinetic_over_friction_window.value,
                             q.unbalanced_mean};
  bool passed = true;
  for (int k = 0; k < 4; ++k) passed = passed && measures[k] < bounds[k];  // NaN fails
  const io::Group g = root.create_group("quasi_static");
  g.set_attribute("max_inertial_number", measures[0]);
  g.set_attribute("max_kinetic_over_elastic", measures[1]);
  g.set_attribute("max_kinetic_over_friction_work", measures[2]);
  g.set_attribute("mean_unbalanced_force_ratio", measures[3]);
  g.set_attribute("bound_inertial_number", bounds[0]);
  g.set_attribute("bound_kinetic_over_elastic", bounds[1]);
  g.set_attribute("bound_kinetic_over_friction_work", bounds[2]);
  g.set_attribute("bound_unbalanced_force_ratio", bounds[3]);
  g.set_attribute("strain_window", params.real("strain_window"));
  g.set_attribute("passed", std::int64_t{passed ? 1 : 0});
  g.set_attribute("pressure_error_rms", pressure_error_rms);
  g.set_attribute("pressure_error_max", pressure_error_max);
  g.set_attribute("servo_work", servo_work);
  return q;
}

}  // namespace graintrace::report
