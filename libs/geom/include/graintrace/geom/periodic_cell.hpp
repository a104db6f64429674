// The periodic cell: a parallelepiped spanned by the columns of H (lattice vectors) that
// deforms with a homogeneous velocity gradient L, so that H' = L H (DESIGN.md §3). Holds the
// conversions between Cartesian and fractional coordinates, wrapping into the cell, the
// minimum image and explicit image shifts for contacts across any face, edge or corner, and
// the affine velocity field L x of the deformation.
#pragma once
#include <graintrace/geom/vector.hpp>

namespace graintrace::geom {

/// A point wrapped into the cell and the lattice shift that was removed from it.
struct Wrapped {
  Vec3 position;   ///< wrapped position, m (fractional coordinates in [0, 1))
  Vec3i shift;     ///< integer lattice shift n with position = original - H n
};

/// A separation vector reduced to its nearest periodic image.
struct MinimumImage {
  Vec3 separation;  ///< b - a + H n, m
  Vec3i shift;      ///< the image n that was added
};

class PeriodicCell {
 public:
  /// Unit cube, at rest.
  PeriodicCell();
  /// Cell with lattice vectors as the columns of `lattice`, m; velocity gradient zero.
  explicit PeriodicCell(const Mat3& lattice);
  /// Rectangular box with edges lx, ly, lz, m.
  [[nodiscard]] static PeriodicCell box(double lx, double ly, double lz);

  /// H: lattice vectors as columns, m.
  [[nodiscard]] const Mat3& lattice() const { return lattice_; }
  /// H^-1, 1/m.
  [[nodiscard]] const Mat3& inverse_lattice() const { return inverse_; }
  /// L: velocity gradient of the affine field, L[i][j] = d v_i / d x_j, 1/s.
  [[nodiscard]] const Mat3& velocity_gradient() const { return velocity_gradient_; }
  /// H' = L H, m/s.
  [[nodiscard]] Mat3 lattice_rate() const { return velocity_gradient_ * lattice_; }
  /// Volume det H, m^3.
  [[nodiscard]] double volume() const { return volume_; }
  /// Distance between opposite faces along each lattice direction, m (V / |h_b x h_c|).
  [[nodiscard]] Vec3 face_widths() const;

  /// Replace H (lattice vectors as columns, m); throws bad_input if not right-handed.
  void set_lattice(const Mat3& lattice);
  /// Set L, 1/s.
  void set_velocity_gradient(const Mat3& velocity_gradient) { velocity_gradient_ = velocity_gradient; }
  /// Advance H over dt by H <- H + dt L H (first order, consistent with the particle drift).
  void advance(double dt);

  /// Fractional coordinates s = H^-1 x.
  [[nodiscard]] Vec3 to_fractional(const Vec3& position) const { return inverse_ * position; }
  /// Cartesian x = H s, m.
  [[nodiscard]] Vec3 to_cartesian(const Vec3& fractional) const { return lattice_ * fractional; }
  /// Wrap a position into the cell (fractional coordinates in [0, 1)).
  [[nodiscard]] Wrapped wrap(const Vec3& position) const;
  /// Offset H n of the periodic image n, m.
  [[nodiscard]] Vec3 image_offset(const Vec3i& shift) const { return lattice_ * shift.cast<double>(); }
  /// Separation b - a through the nearest image (fractional rounding; exact for cells that
  /// are not strongly sheared, and for any cell when |separation| < half the smallest width).
  [[nodiscard]] MinimumImage minimum_image(const Vec3& a, const Vec3& b) const;
  /// Separation b + H n - a through an explicit image n, m.
  [[nodiscard]] Vec3 separation(const Vec3& a, const Vec3& b, const Vec3i& shift) const {
    return b + image_offset(shift) - a;
  }

  /// Affine velocity L x at x, m/s.
  [[nodiscard]] Vec3 affine_velocity(const Vec3& position) const { return velocity_gradient_ * position; }
  /// Velocity L (H n) of the image shift n relative to the original, m/s.
  [[nodiscard]] Vec3 image_velocity(const Vec3i& shift) const {
    return velocity_gradient_ * image_offset(shift);
  }

 private:
  void refresh();

  Mat3 lattice_;            ///< H, m
  Mat3 inverse_;            ///< H^-1, 1/m
  Mat3 velocity_gradient_;  ///< L, 1/s
  double volume_ = 1.0;     ///< det H, m^3
};

}  // namespace graintrace::geom
