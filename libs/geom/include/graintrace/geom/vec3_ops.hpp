// Component-wise Vec3 arithmetic for the kernel's hot loops. Eigen vectorises a 3-vector of
// doubles as one 2-wide packet plus a scalar, which costs shuffles and partial loads on every
// dot and cross product; the contact loop runs a few dozen of them per pair, so there these
// plain scalar forms are much cheaper (and fix the order of every sum, left to right).
#pragma once
#include <graintrace/geom/vector.hpp>

namespace graintrace::geom {

/// a . b, summed x + y + z.
[[nodiscard]] inline double dot3(const Vec3& a, const Vec3& b) { return a.x() * b.x() + a.y() * b.y() + a.z() * b.z(); }
/// |a|^2, summed x + y + z.
[[nodiscard]] inline double norm2(const Vec3& a) { return a.x() * a.x() + a.y() * a.y() + a.z() * a.z(); }
/// a x b.
[[nodiscard]] inline Vec3 cross3(const Vec3& a, const Vec3& b) {
  return {a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x()};
}
/// s a.
[[nodiscard]] inline Vec3 scale3(double s, const Vec3& a) { return {s * a.x(), s * a.y(), s * a.z()}; }
/// a + b.
[[nodiscard]] inline Vec3 add3(const Vec3& a, const Vec3& b) { return {a.x() + b.x(), a.y() + b.y(), a.z() + b.z()}; }
/// a - b.
[[nodiscard]] inline Vec3 sub3(const Vec3& a, const Vec3& b) { return {a.x() - b.x(), a.y() - b.y(), a.z() - b.z()}; }
/// a + s b.
[[nodiscard]] inline Vec3 axpy3(const Vec3& a, double s, const Vec3& b) {
  return {a.x() + s * b.x(), a.y() + s * b.y(), a.z() + s * b.z()};
}
/// M a, each row summed left to right.
[[nodiscard]] inline Vec3 mul3(const Mat3& m, const Vec3& a) {
  return {m(0, 0) * a.x() + m(0, 1) * a.y() + m(0, 2) * a.z(), m(1, 0) * a.x() + m(1, 1) * a.y() + m(1, 2) * a.z(),
          m(2, 0) * a.x() + m(2, 1) * a.y() + m(2, 2) * a.z()};
}

}  // namespace graintrace::geom
