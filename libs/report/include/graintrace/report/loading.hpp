// What the paper's DEM Methods section reports about the loading, computed from a triax
// file's /series (data_schema/triax.yaml): the quasi-static diagnostics beside the paper's
// bounds, and the stress-strain curve of Fig. 3 with its peak friction angle.
//
// Definitions (the paper states the bounds, not how it measured them):
// - s = -eps11, the compressive axial log strain; volumetric strain eps_v = eps11+eps22+eps33
//   = ln(V/V0) (dilation positive).
// - inertial number: the stored /series/inertial_number (I = gamma_dot sqrt(m/(p D50))), max.
// - kinetic / elastic: (translational + rotational kinetic energy) / elastic energy per
//   sample, max over samples with elastic energy > 0.
// - kinetic / friction work per 1 % strain: for each sample t whose loading coordinate u_t
//   (accumulated |ds|) is at least u_0 + window, the largest kinetic energy in [u_t - window,
//   u_t] over the friction work done in that window (cumulative /series/friction_work,
//   linearly interpolated at u_t - window); max over t. A loading shorter than the window
//   gives one ratio: largest kinetic energy over the whole friction work scaled to the window.
// - unbalanced force: mean (and max) of /series/unbalanced_force_ratio.
// - friction angle phi = asin((sigma1 - sigma3) / (sigma1 + sigma3)) with sigma1 >= sigma3 the
//   largest and smallest principal stresses (compression positive) of the full tensor.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "graintrace/core/params.hpp"
#include "graintrace/io/h5.hpp"

namespace graintrace::report {

/// /series of a triax file, one entry per sample.
struct LoadingSeries {
  std::vector<std::int64_t> step;
  std::vector<double> time;                        ///< s
  std::vector<std::array<double, 3>> strain;       ///< log strains eps11, eps22, eps33
  std::vector<std::array<double, 6>> stress;       ///< Pa, 11 22 33 12 13 23, compression-positive
  std::vector<double> pressure;                    ///< p, Pa
  std::vector<double> deviator_stress;             ///< q, Pa
  std::vector<double> void_ratio;
  std::vector<double> coordination;
  std::vector<std::int64_t> contact_count;
  std::vector<double> kinetic_energy;              ///< translational + rotational, J
  std::vector<double> elastic_energy;              ///< J
  std::vector<double> friction_work;               ///< cumulative, J
  std::vector<double> unbalanced_force_ratio;
  std::vector<double> inertial_number;
  [[nodiscard]] std::size_t size() const { return step.size(); }
  /// s = -eps11 of sample k.
  [[nodiscard]] double axial(std::size_t k) const { return -strain[k][0]; }
  /// eps_v of sample k.
  [[nodiscard]] double volumetric(std::size_t k) const { return strain[k][0] + strain[k][1] + strain[k][2]; }
};

/// Reads /series of a validated triax file.
[[nodiscard]] LoadingSeries read_series(const io::Group& root);

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

/// A maximum over the samples and where it occurred.
struct Extremum {
  double value = k_nan;     ///< NaN when no sample qualifies
  double axial = k_nan;     ///< s = -eps11 there
  std::size_t index = 0;    ///< sample
};

/// The four quasi-static measures of the paper's DEM Methods section.
struct QuasiStatic {
  Extremum inertial_number;              ///< max I
  Extremum kinetic_over_elastic;         ///< max E_k / E_el
  Extremum kinetic_over_friction_window; ///< max E_k / W_friction per window (`axial`: window end)
  bool window_scaled = false;            ///< loading shorter than the window: whole loading scaled
  double window = 0.01;                  ///< strain window
  double unbalanced_mean = k_nan;        ///< mean unbalanced-force ratio
  Extremum unbalanced_max;               ///< max unbalanced-force ratio
};

/// Computes them (definitions above).
[[nodiscard]] QuasiStatic quasi_static(const LoadingSeries& series, double window = 0.01);

/// Writes a loading stage's /quasi_static group (data_schema/triax.yaml): the four measures of
/// `quasi_static` over the /series already in `root`, each beside its bound (the stage's keys
/// bound_inertial_number, bound_kinetic_over_elastic, bound_kinetic_over_friction_work,
/// bound_unbalanced_force_ratio, over key strain_window), passed (NaN fails), and what the
/// lateral servo did. Returns the measures.
QuasiStatic write_quasi_static(const io::Group& root, const Params& params, double pressure_error_rms,
                               double pressure_error_max, double servo_work);

/// phi of one stress (degrees); NaN when sigma1 + sigma3 <= 0.
[[nodiscard]] double friction_angle_deg(const std::array<double, 6>& stress);

/// Peak of phi over the loading.
struct PeakFriction {
  double angle_deg = k_nan;   ///< phi at the peak
  double axial = k_nan;       ///< s = -eps11 there
  double stress_ratio = k_nan;///< q/p there
  double sigma1 = k_nan;      ///< Pa
  double sigma3 = k_nan;      ///< Pa
  std::size_t index = 0;
};
[[nodiscard]] PeakFriction peak_friction(const LoadingSeries& series);

}  // namespace graintrace::report
