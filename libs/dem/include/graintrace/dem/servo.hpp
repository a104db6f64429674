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
///
/// The lateral feedback acts on the mean stress low-pass filtered over `filter_time` (first
/// order), so it does not chase the step-to-step flicker of contact forces, and has an
/// integral term (time constant `integral_time`) that learns the lateral rate the packing's
/// dilatancy needs, so p is held without the steady offset a proportional servo leaves
/// (dp/dt = 2K(r + d): a steady dilatancy rate d costs a proportional servo an error 2K tau d).
/// Closed loop with the real stiffness g K (g <= 1: the affine K is an upper bound): e'' +
/// (g/tau) e' + g/(tau tau_i) e = 0, damping ratio 0.5 sqrt(g tau_i / tau); tau_i = 10 tau
/// keeps it above 0.7 for g >= 0.2. The integral is clamped to max_lateral_rate (no windup).
///
/// What the servo does to the packing is measured as it runs (State): the rms and max of the
/// instantaneous relative p error and the work of the pressure error on the volume change,
/// W = -sum (p - p_target) dV: energy a servo fed into (W > 0) or drew from the packing beyond
/// what the target pressure does; an ideal constant-p boundary has W = 0.
class TriaxialServo final : public CellController {
 public:
  struct Options {
    double axial_strain_rate = -1.0;   ///< L11, 1/s (negative: compression)
    double target_pressure = 100.0e3;  ///< p held, Pa
    double relaxation_time = 1.0e-5;   ///< time over which the controller removes the error, s
    double max_lateral_rate = 10.0;    ///< bound on the feedback part of L22, L33, 1/s
    bool equal_lateral_rates = true;   ///< L22 = L33 (paper); false: servo sigma22 and sigma33 separately
    double filter_time = 0.0;          ///< low-pass time constant of the stress it acts on, s (0: none)
    double integral_time = 0.0;        ///< integral time constant, s (0: proportional only)
  };
  /// Everything the servo carries from step to step (checkpointed with the run).
  struct State {
    bool primed = false;            ///< the filter holds a value
    Mat3 filtered_stress = Mat3::Zero();  ///< Pa
    double integral_rate = 0.0;     ///< 1/s
    double error_work = 0.0;        ///< -sum (p - p_target) dV, J
    double error_square_sum = 0.0;  ///< sum of ((p - p_target) / p_target)^2 over steps
    double error_max = 0.0;         ///< max |p - p_target| / p_target
    std::int64_t samples = 0;       ///< steps counted
  };
  explicit TriaxialServo(Options options) : options_(options) {}
  [[nodiscard]] Mat3 velocity_gradient(const ControlInput& input) override;
  /// Relative error (p - p_target) / p_target at the last call (instantaneous stress).
  [[nodiscard]] double relative_error() const { return relative_error_; }
  [[nodiscard]] const Options& options() const { return options_; }
  [[nodiscard]] const State& state() const { return state_; }
  void set_state(const State& state) { state_ = state; }
  /// rms of the relative p error over the steps so far (0 before the first).
  [[nodiscard]] double error_rms() const;

 private:
  Options options_;
  State state_;
  double relative_error_ = 0.0;
};

}  // namespace graintrace::dem
