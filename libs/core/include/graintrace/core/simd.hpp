// Portable number types for kernels written once over "a number": `double` (one lane) and
// packs of doubles (GCC/Clang vector extensions: 2 lanes on SSE2, the x86-64 baseline; 4 lanes
// where the translation unit is compiled for AVX). A kernel template over T uses only the
// operators (+ - * / and comparisons), `select`, `sqrt`, `any`, `all`, `land`, `lor` and the
// V3<T> forms below, so every width runs the same expressions in the same order. IEEE-754
// makes + - * / and sqrt correctly rounded in every lane, and nothing here fuses a multiply
// and an add (build with -ffp-contract=off), so each lane has the bits of the scalar path.
// Intrinsics live only in this header (as GROMACS confines them to its SIMD module).
#pragma once
#include <cmath>
#include <cstddef>

#if defined(__SSE2__) && (defined(__GNUC__) || defined(__clang__))
#define GRAINTRACE_SIMD_SSE2 1
#include <emmintrin.h>
#endif
#if defined(__AVX__) && (defined(__GNUC__) || defined(__clang__))
#define GRAINTRACE_SIMD_AVX 1
#include <immintrin.h>
#endif

namespace graintrace::simd {

/// Width and mask type of a number type.
template <class T>
struct Traits;

template <>
struct Traits<double> {
  static constexpr int width = 1;
  using Mask = bool;
};

// ---- one lane ------------------------------------------------------------------------------
[[nodiscard]] inline double select(bool mask, double yes, double no) { return mask ? yes : no; }
[[nodiscard]] inline double sqrt(double a) { return std::sqrt(a); }
[[nodiscard]] inline bool any(bool mask) { return mask; }
[[nodiscard]] inline bool all(bool mask) { return mask; }
[[nodiscard]] inline bool land(bool a, bool b) { return a && b; }
[[nodiscard]] inline bool lor(bool a, bool b) { return a || b; }
[[nodiscard]] inline double lane(double a, int) { return a; }
[[nodiscard]] inline bool lane(bool a, int) { return a; }
inline void set_lane(double& a, int, double value) { a = value; }

#if GRAINTRACE_SIMD_SSE2
// ---- two lanes (SSE2) ----------------------------------------------------------------------
using f64x2 = double __attribute__((vector_size(16)));  ///< two doubles
using m64x2 = decltype(f64x2{} < f64x2{});  ///< two lane masks (all ones / zeros)

template <>
struct Traits<f64x2> {
  static constexpr int width = 2;
  using Mask = m64x2;
};

[[nodiscard]] inline f64x2 select(m64x2 mask, f64x2 yes, f64x2 no) {
  return reinterpret_cast<f64x2>((mask & reinterpret_cast<m64x2>(yes)) | (~mask & reinterpret_cast<m64x2>(no)));
}
[[nodiscard]] inline f64x2 sqrt(f64x2 a) { return reinterpret_cast<f64x2>(_mm_sqrt_pd(reinterpret_cast<__m128d>(a))); }
[[nodiscard]] inline bool any(m64x2 mask) { return _mm_movemask_pd(reinterpret_cast<__m128d>(mask)) != 0; }
[[nodiscard]] inline bool all(m64x2 mask) { return _mm_movemask_pd(reinterpret_cast<__m128d>(mask)) == 3; }
[[nodiscard]] inline m64x2 land(m64x2 a, m64x2 b) { return a & b; }
[[nodiscard]] inline m64x2 lor(m64x2 a, m64x2 b) { return a | b; }
[[nodiscard]] inline double lane(f64x2 a, int k) { return a[k]; }
[[nodiscard]] inline bool lane(m64x2 a, int k) { return a[k] != 0; }
inline void set_lane(f64x2& a, int k, double value) { a[k] = value; }
#endif

#if GRAINTRACE_SIMD_AVX
// ---- four lanes (AVX) ----------------------------------------------------------------------
using f64x4 = double __attribute__((vector_size(32)));
using m64x4 = decltype(f64x4{} < f64x4{});

template <>
struct Traits<f64x4> {
  static constexpr int width = 4;
  using Mask = m64x4;
};

[[nodiscard]] inline f64x4 select(m64x4 mask, f64x4 yes, f64x4 no) {
  return reinterpret_cast<f64x4>((mask & reinterpret_cast<m64x4>(yes)) | (~mask & reinterpret_cast<m64x4>(no)));
}
[[nodiscard]] inline f64x4 sqrt(f64x4 a) { return reinterpret_cast<f64x4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(a))); }
[[nodiscard]] inline bool any(m64x4 mask) { return _mm256_movemask_pd(reinterpret_cast<__m256d>(mask)) != 0; }
[[nodiscard]] inline bool all(m64x4 mask) { return _mm256_movemask_pd(reinterpret_cast<__m256d>(mask)) == 15; }
[[nodiscard]] inline m64x4 land(m64x4 a, m64x4 b) { return a & b; }
[[nodiscard]] inline m64x4 lor(m64x4 a, m64x4 b) { return a | b; }
[[nodiscard]] inline double lane(f64x4 a, int k) { return a[k]; }
[[nodiscard]] inline bool lane(m64x4 a, int k) { return a[k] != 0; }
inline void set_lane(f64x4& a, int k, double value) { a[k] = value; }
#endif

template <class T>
inline constexpr int width = Traits<T>::width;
template <class T>
using Mask = typename Traits<T>::Mask;

/// Every lane equal to `a`.
template <class T>
[[nodiscard]] inline T splat(double a) {
  if constexpr (width<T> == 1) {
    return a;
  } else {
    return T{} + a;
  }
}

// ---- 3-vectors over a number type (each sum left to right, as geom::dot3 and friends) ------
template <class T>
struct V3 {
  T x, y, z;
};

template <class T>
[[nodiscard]] inline T dot(const V3<T>& a, const V3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T>
[[nodiscard]] inline T norm2(const V3<T>& a) { return a.x * a.x + a.y * a.y + a.z * a.z; }
template <class T>
[[nodiscard]] inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T, class S>
[[nodiscard]] inline V3<T> scale(S s, const V3<T>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T>
[[nodiscard]] inline V3<T> add(const V3<T>& a, const V3<T>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T>
[[nodiscard]] inline V3<T> sub(const V3<T>& a, const V3<T>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
/// a + s b.
template <class T, class S>
[[nodiscard]] inline V3<T> axpy(const V3<T>& a, S s, const V3<T>& b) { return {a.x + s * b.x, a.y + s * b.y, a.z + s * b.z}; }
template <class T>
[[nodiscard]] inline V3<T> select(Mask<T> mask, const V3<T>& yes, const V3<T>& no) {
  return {select(mask, yes.x, no.x), select(mask, yes.y, no.y), select(mask, yes.z, no.z)};
}
template <class T>
[[nodiscard]] inline V3<T> zero3() { return {splat<T>(0.0), splat<T>(0.0), splat<T>(0.0)}; }

/// Lane-major transpose between W contiguous records of `stride` doubles (record q at
/// rows[q]) and one record of `stride` numbers of type T (lane q of number m = rows[q][m]).
/// A record over T is any struct made only of T members (static_assert the size at the use).
template <class T>
inline void gather_records(T* out, double* const* rows, std::size_t stride) {
  for (std::size_t m = 0; m < stride; ++m) {
    for (int q = 0; q < width<T>; ++q) set_lane(out[m], q, rows[q][m]);
  }
}
/// The inverse of gather_records for the first `lanes` lanes.
template <class T>
inline void scatter_records(const T* in, double* const* rows, std::size_t stride, int lanes) {
  for (std::size_t m = 0; m < stride; ++m) {
    for (int q = 0; q < lanes; ++q) rows[q][m] = lane(in[m], q);
  }
}

}  // namespace graintrace::simd
