// Cell controllers: objects that choose the cell's velocity gradient L each step from the
// current stress. IsotropicServo drives the mean stress p to a target by a uniform strain rate;
// TriaxialServo imposes the axial rate L11 and adjusts the lateral rates L22 = L33 to hold p
// (the paper's constant-p triaxial compression).
//
// Both are stiffness-aware proportional controllers: the strain rate that would remove the
// stress error within `relaxation_time`, using the kernel's affine estimate K of the bulk
// stiffness (sum_c k_n |l|^2 / 9V, an upper bound, so the real response is slower and
// stable), clamped to a maximum rate; with no contacts (K = 0) the cell moves at the maximum
// rate. Because the affine K overestimates the packing's real stiffness several-fold (more
// near jamming), short relaxation times still respond smoothly: the tests use 8 dt
// (isotropic, local damping 0.7) and 3 dt (triaxial at 1e-6 strain per step, damping 0.3).
// Longer relaxation times give a slower, more quasi-static approach.
#pragma once
#include <graintrace/geom/periodic_cell.hpp>

#include <cstdint>

namespace graintrace::dem {

using geom::Mat3;

/// What a controller sees each step.
struct ControlInput {
  const geom::PeriodicCell& cell;  ///< the cell (H and the current L)
  Mat3 stress;                     ///< total stress, contact + kinetic, compression-positive, Pa
  double bulk_stiffness;           ///< affine estimate of dp / d(volumetric strain), Pa
  double time;                     ///< s
  std::int64_t step;               ///< steps taken
  double time_step;                ///< s
};

class CellController {
 public:
  virtual ~CellController() = default;
  /// The velocity gradient L (1/s) to apply over the coming step.
  [[nodiscard]] virtual Mat3 velocity_gradient(const ControlInput& input) = 0;
};

/// Isotropic compression or expansion to a target mean stress.
class IsotropicServo final : public CellController {
 public:
  struct Options {
    double target_pressure = 100.0e3;  ///< p target, Pa
    double relaxation_time = 1.0e-5;   ///< time over which the controller removes the error, s
    double max_strain_rate = 10.0;     ///< bound on |L_ii|, 1/s
  };
  explicit IsotropicServo(Options options) : options_(options) {}
  [[nodiscard]] Mat3 velocity_gradient(const ControlInput& input) override;
  /// Relative error (p - p_target) / p_target at the last call.
  [[nodiscard]] double relative_error() const { return relative_error_; }
  [[nodiscard]] const Options& options() const { return options_; }

 private:
  Options options_;
  double relative_error_ = -1.0;
};

/// Triaxial loading at constant mean stress: L11 given, L22 = L33 servo-controlled.
class TriaxialServo final : public CellController {
 public:
  struct Options {
    double axial_strain_rate = -1.0;   ///< L11, 1/s (negative: compression)
    double target_pressure = 100.0e3;  ///< p held, Pa
    double relaxation_time = 1.0e-5;   ///< time over which the controller removes the error, s
    double max_lateral_rate = 10.0;    ///< bound on the feedback part of L22, L33, 1/s
    bool equal_lateral_rates = true;   ///< L22 = L33 (paper); false: servo sigma22 and sigma33 separately
  };
  explicit TriaxialServo(Options options) : options_(options) {}
  [[nodiscard]] Mat3 velocity_gradient(const ControlInput& input) override;
  /// Relative error (p - p_target) / p_target at the last call.
  [[nodiscard]] double relative_error() const { return relative_error_; }
  [[nodiscard]] const Options& options() const { return options_; }

 private:
  Options options_;
  double relative_error_ = 0.0;
};

}  // namespace graintrace::dem
