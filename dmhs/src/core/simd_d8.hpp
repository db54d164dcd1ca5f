#pragma once
// Eight doubles in one register (AVX-512) for the window sweeps of the pair terms
// (neighbors/window_sweep.hpp), with a portable stand-in of eight scalars where the
// build has no AVX-512. Both give the same numbers bit for bit: every operation is
// one IEEE operation per lane (no fused multiply-add: the project builds with
// -ffp-contract=off and the intrinsics below never contract), masked-off lanes read
// as zero, and the horizontal sum adds the lanes in one fixed tree,
//   ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7)),
// in either form. Only what the pair terms need is here.
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
#define DMHS_SIMD_AVX512 1
// GCC 12's masked-load intrinsics start from an undefined register: a false
// "may be used uninitialised" inside the header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#else
#define DMHS_SIMD_AVX512 0
#endif

namespace dmhs::simd {

/// Lane mask: bit l for lane l.
using Mask8 = std::uint8_t;

/// The lanes [0, count) for count <= 8 (all eight for count >= 8).
inline Mask8 first_lanes(std::uint32_t count) {
  return count >= 8 ? Mask8{0xFF} : static_cast<Mask8>((1u << count) - 1u);
}

#if DMHS_SIMD_AVX512

struct D8 {
  __m512d v;
  D8() : v(_mm512_setzero_pd()) {}
  explicit D8(__m512d x) : v(x) {}
  D8(double s) : v(_mm512_set1_pd(s)) {}  // NOLINT: a scalar broadcasts
};
inline D8 operator+(D8 a, D8 b) { return D8(_mm512_add_pd(a.v, b.v)); }
inline D8 operator-(D8 a, D8 b) { return D8(_mm512_sub_pd(a.v, b.v)); }
inline D8 operator*(D8 a, D8 b) { return D8(_mm512_mul_pd(a.v, b.v)); }
inline D8 operator/(D8 a, D8 b) { return D8(_mm512_div_pd(a.v, b.v)); }
inline D8 operator-(D8 a) { return D8(_mm512_sub_pd(_mm512_setzero_pd(), a.v)); }
inline D8 sqrt(D8 a) { return D8(_mm512_sqrt_pd(a.v)); }
inline Mask8 less(D8 a, D8 b) { return static_cast<Mask8>(_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)); }
inline Mask8 greater(D8 a, D8 b) { return static_cast<Mask8>(_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)); }
/// a where m, else 0.
inline D8 keep(Mask8 m, D8 a) { return D8(_mm512_maskz_mov_pd(m, a.v)); }
/// a where m, else b.
inline D8 select(Mask8 m, D8 a, D8 b) { return D8(_mm512_mask_blend_pd(m, b.v, a.v)); }
/// a + b where m, else a.
inline D8 add_where(Mask8 m, D8 a, D8 b) { return D8(_mm512_mask_add_pd(a.v, m, a.v, b.v)); }
/// a - b where m, else a.
inline D8 sub_where(Mask8 m, D8 a, D8 b) { return D8(_mm512_mask_sub_pd(a.v, m, a.v, b.v)); }
/// p[0..8) where m (lanes outside m are not read and come out 0).
inline D8 load(Mask8 m, const double* p) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  return D8(_mm512_maskz_loadu_pd(m, p));
#pragma GCC diagnostic pop
}
/// All eight lanes of p[0..8) / into p[0..8).
inline D8 load(const double* p) { return D8(_mm512_loadu_pd(p)); }
inline void store(double* p, D8 a) { _mm512_storeu_pd(p, a.v); }
/// p[l] += a_l for the lanes l in m (the others are not touched).
inline void add_to(Mask8 m, double* p, D8 a) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  _mm512_mask_storeu_pd(p, m, _mm512_add_pd(_mm512_maskz_loadu_pd(m, p), a.v));
#pragma GCC diagnostic pop
}
/// p[l] -= a_l for the lanes l in m (add_to(m, p, -a) without forming -a).
inline void sub_from(Mask8 m, double* p, D8 a) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  _mm512_mask_storeu_pd(p, m, _mm512_sub_pd(_mm512_maskz_loadu_pd(m, p), a.v));
#pragma GCC diagnostic pop
}
/// p[l] = (p[l] + a_l) - b_l for the lanes l in m: add_to(m, p, a) then sub_from(m, p, b),
/// with one load and one store. (Two masked stores and loads of the same lanes back to
/// back stall: a masked store does not forward to the load after it, which then waits
/// until the store has left the store buffer -- 15 % of a sweep measured.)
inline void add_sub_to(Mask8 m, double* p, D8 a, D8 b) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  _mm512_mask_storeu_pd(p, m, _mm512_sub_pd(_mm512_add_pd(_mm512_maskz_loadu_pd(m, p), a.v), b.v));
#pragma GCC diagnostic pop
}
/// Lanes l in m whose byte p[l] equals b (bytes outside m are not read).
inline Mask8 bytes_equal(Mask8 m, const std::uint8_t* p, std::uint8_t b) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  const __m128i bytes = _mm_maskz_loadu_epi8(static_cast<__mmask16>(m), p);
#pragma GCC diagnostic pop
  return static_cast<Mask8>(_mm_mask_cmpeq_epi8_mask(static_cast<__mmask16>(m), bytes, _mm_set1_epi8(static_cast<char>(b))));
}
/// ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7))
inline double sum(D8 a) {
  // (The zero-masked extracts: GCC 12 warns of the plain ones' undefined pass-through
  // operand where the sum is inlined into some loops.)
  const __m256d h = _mm256_add_pd(_mm512_maskz_extractf64x4_pd(0xF, a.v, 0), _mm512_maskz_extractf64x4_pd(0xF, a.v, 1));  // l + l+4
  const __m128d q = _mm_add_pd(_mm256_castpd256_pd128(h), _mm256_extractf128_pd(h, 1));           // (0+4)+(2+6), (1+5)+(3+7)
  return _mm_cvtsd_f64(_mm_add_sd(q, _mm_unpackhi_pd(q, q)));
}

#else

struct D8 {
  double v[8];
  D8() : v{} {}
  D8(double s) : v{s, s, s, s, s, s, s, s} {}  // NOLINT: a scalar broadcasts
};
template <class Op>
inline D8 lanewise(D8 a, D8 b, Op op) {
  D8 r;
  for (int l = 0; l < 8; ++l) r.v[l] = op(a.v[l], b.v[l]);
  return r;
}
inline D8 operator+(D8 a, D8 b) { return lanewise(a, b, [](double x, double y) { return x + y; }); }
inline D8 operator-(D8 a, D8 b) { return lanewise(a, b, [](double x, double y) { return x - y; }); }
inline D8 operator*(D8 a, D8 b) { return lanewise(a, b, [](double x, double y) { return x * y; }); }
inline D8 operator/(D8 a, D8 b) { return lanewise(a, b, [](double x, double y) { return x / y; }); }
inline D8 operator-(D8 a) { return lanewise(D8(0.0), a, [](double x, double y) { return x - y; }); }
inline D8 sqrt(D8 a) {
  for (double& x : a.v) x = std::sqrt(x);
  return a;
}
inline Mask8 less(D8 a, D8 b) {
  Mask8 m = 0;
  for (int l = 0; l < 8; ++l) m = static_cast<Mask8>(m | (a.v[l] < b.v[l] ? 1u << l : 0u));
  return m;
}
inline Mask8 greater(D8 a, D8 b) { return less(b, a); }
inline D8 keep(Mask8 m, D8 a) {
  for (int l = 0; l < 8; ++l) a.v[l] = (m >> l) & 1u ? a.v[l] : 0.0;
  return a;
}
inline D8 select(Mask8 m, D8 a, D8 b) {
  for (int l = 0; l < 8; ++l) a.v[l] = (m >> l) & 1u ? a.v[l] : b.v[l];
  return a;
}
inline D8 add_where(Mask8 m, D8 a, D8 b) {
  for (int l = 0; l < 8; ++l) a.v[l] = (m >> l) & 1u ? a.v[l] + b.v[l] : a.v[l];
  return a;
}
inline D8 sub_where(Mask8 m, D8 a, D8 b) {
  for (int l = 0; l < 8; ++l) a.v[l] = (m >> l) & 1u ? a.v[l] - b.v[l] : a.v[l];
  return a;
}
inline D8 load(Mask8 m, const double* p) {
  D8 r;
  for (int l = 0; l < 8; ++l) r.v[l] = (m >> l) & 1u ? p[l] : 0.0;
  return r;
}
inline D8 load(const double* p) {
  D8 r;
  for (int l = 0; l < 8; ++l) r.v[l] = p[l];
  return r;
}
inline void store(double* p, D8 a) {
  for (int l = 0; l < 8; ++l) p[l] = a.v[l];
}
inline void add_to(Mask8 m, double* p, D8 a) {
  for (int l = 0; l < 8; ++l)
    if ((m >> l) & 1u) p[l] = p[l] + a.v[l];
}
inline void sub_from(Mask8 m, double* p, D8 a) {
  for (int l = 0; l < 8; ++l)
    if ((m >> l) & 1u) p[l] = p[l] - a.v[l];
}
inline void add_sub_to(Mask8 m, double* p, D8 a, D8 b) {
  for (int l = 0; l < 8; ++l)
    if ((m >> l) & 1u) p[l] = (p[l] + a.v[l]) - b.v[l];
}
inline Mask8 bytes_equal(Mask8 m, const std::uint8_t* p, std::uint8_t b) {
  Mask8 r = 0;
  for (int l = 0; l < 8; ++l)
    if ((m >> l) & 1u && p[l] == b) r = static_cast<Mask8>(r | 1u << l);
  return r;
}
inline double sum(D8 a) {
  const double* l = a.v;
  return ((l[0] + l[4]) + (l[2] + l[6])) + ((l[1] + l[5]) + (l[3] + l[7]));
}

#endif

inline D8& operator+=(D8& a, D8 b) { return a = a + b; }

}  // namespace dmhs::simd
