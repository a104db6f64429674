// The periodic cell's conversions, wrapping and minimum image (see periodic_cell.hpp).
#include <graintrace/core/error.hpp>
#include <graintrace/geom/periodic_cell.hpp>

#include <cmath>
#include <string>

namespace graintrace::geom {

PeriodicCell::PeriodicCell() : PeriodicCell(Mat3::Identity()) {}

PeriodicCell::PeriodicCell(const Mat3& lattice) : velocity_gradient_(Mat3::Zero()) { set_lattice(lattice); }

PeriodicCell PeriodicCell::box(double lx, double ly, double lz) {
  return PeriodicCell(Vec3(lx, ly, lz).asDiagonal().toDenseMatrix());
}

void PeriodicCell::set_lattice(const Mat3& lattice) {
  const double det = lattice.determinant();
  if (!(det > 0.0) || !std::isfinite(det)) {
    throw bad_input("periodic cell: lattice matrix H has determinant " + std::to_string(det) +
                    "; expected a right-handed cell with positive volume");
  }
  lattice_ = lattice;
  refresh();
}

void PeriodicCell::advance(double dt) {
  lattice_ += dt * (velocity_gradient_ * lattice_);
  refresh();
}

void PeriodicCell::refresh() {
  volume_ = lattice_.determinant();
  inverse_ = lattice_.inverse();
}

Vec3 PeriodicCell::face_widths() const {
  Vec3 widths;
  for (int a = 0; a < 3; ++a) {
    const Vec3 hb = lattice_.col((a + 1) % 3);
    const Vec3 hc = lattice_.col((a + 2) % 3);
    widths[a] = volume_ / hb.cross(hc).norm();
  }
  return widths;
}

Wrapped PeriodicCell::wrap(const Vec3& position) const {
  const Vec3 s = to_fractional(position);
  Vec3i shift;
  for (int a = 0; a < 3; ++a) shift[a] = static_cast<int>(std::floor(s[a]));
  Vec3 wrapped = position - image_offset(shift);
  // Rounding can leave a fractional coordinate at exactly 1: fold it once more.
  Vec3 sw = to_fractional(wrapped);
  for (int a = 0; a < 3; ++a) {
    if (sw[a] >= 1.0) {
      Vec3i one = Vec3i::Zero();
      one[a] = 1;
      wrapped -= image_offset(one);
      shift[a] += 1;
    } else if (sw[a] < 0.0) {
      Vec3i one = Vec3i::Zero();
      one[a] = 1;
      wrapped += image_offset(one);
      shift[a] -= 1;
    }
  }
  return {wrapped, shift};
}

MinimumImage PeriodicCell::minimum_image(const Vec3& a, const Vec3& b) const {
  const Vec3 ds = to_fractional(b - a);
  Vec3i shift;
  for (int k = 0; k < 3; ++k) shift[k] = -static_cast<int>(std::lround(ds[k]));
  return {separation(a, b, shift), shift};
}

}  // namespace graintrace::geom
