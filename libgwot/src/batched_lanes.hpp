// SIMD lanes of the batched GW solver (included by batched.cpp only): vector types of one
// register's width (AVX-512, else 32 bytes) on any instruction set, lane masks, masked select / divide, a
// lane-wise exp, integer lane counters, and flushing subnormals for the solver's duration.
#pragma once

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif
#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "gwot/types.hpp"

namespace gwot {
namespace {  // internal linkage, as when it was part of batched.cpp, its only includer

// ---------------------------------------------------------------------------------------------
// SIMD lanes. A Lane holds one value of W problems: one AVX-512 register (8 doubles or 16
// floats) when the build targets AVX-512, else 32 bytes (4 doubles or 8 floats: one AVX
// register), so that a block's working set stays in the 16 registers AVX2 has (64-byte lanes
// there spill most of the sweep to the stack: 3 times slower on an AVX2 EPYC, docs/benchmarks.md).
// GCC / Clang vector extensions give its arithmetic on any instruction set. Each lane runs its
// own problem's operations, so the values do not depend on W. A Mask holds one bit per lane
// (bit l: lane l). With AVX-512 the masked operations below are single instructions on
// k-registers; otherwise they are built from vector compares.
#if defined(__AVX512F__)
#define GWOT_LANE_BYTES 64
#else
#define GWOT_LANE_BYTES 32
#endif
typedef double gwot_vd __attribute__((vector_size(GWOT_LANE_BYTES)));
typedef long long gwot_vl __attribute__((vector_size(GWOT_LANE_BYTES)));
typedef float gwot_vf __attribute__((vector_size(GWOT_LANE_BYTES)));
typedef int gwot_vi __attribute__((vector_size(GWOT_LANE_BYTES)));
typedef int gwot_vdi __attribute__((vector_size(GWOT_LANE_BYTES / 2)));  // one int per double lane

using Mask = unsigned;

template <class S>
struct SimdTypes;
template <>
struct SimdTypes<double> {
  using V = gwot_vd;
  using I = gwot_vl;  // the same lanes as integers (bit masks, compare results)
  using IE = long long;
  using Int = gwot_vdi;  // one int per lane
  static constexpr int W = GWOT_LANE_BYTES / 8;
};
template <>
struct SimdTypes<float> {
  using V = gwot_vf;
  using I = gwot_vi;
  using IE = int;
  using Int = gwot_vi;
  static constexpr int W = GWOT_LANE_BYTES / 4;
};

template <class S>
constexpr int lanes_for() {
  return SimdTypes<S>::W;
}
template <class S>
constexpr Mask all_lanes() {
  return Mask((1ull << SimdTypes<S>::W) - 1);
}

template <class V>
struct LaneOf;
template <>
struct LaneOf<gwot_vd> {
  using S = double;
};
template <>
struct LaneOf<gwot_vf> {
  using S = float;
};
template <class V>
using ScalarOf = typename LaneOf<V>::S;

template <class V>
inline V splat(ScalarOf<V> x) {
  V v;
  for (std::size_t l = 0; l < sizeof(V) / sizeof(x); ++l) v[l] = x;
  return v;
}

// Integer vector with all bits set in the lanes of m.
template <class V>
inline typename SimdTypes<ScalarOf<V>>::I lane_bits(Mask m) {
  using I = typename SimdTypes<ScalarOf<V>>::I;
  using IE = typename SimdTypes<ScalarOf<V>>::IE;
  I bit, mm;
  for (std::size_t l = 0; l < sizeof(V) / sizeof(ScalarOf<V>); ++l) {
    bit[l] = IE(1) << l;
    mm[l] = IE(m);
  }
  return (mm & bit) != 0;
}
template <class I>
inline Mask bits_of(const I& c) {  // c: a vector compare result (-1 / 0 per lane)
#if defined(__AVX__) && !defined(__AVX512F__)
  // 32-byte lanes: the sign bits in one instruction (each lane of c is all ones or zero).
  if constexpr (sizeof(I) == 32 && sizeof(c[0]) == 8) return Mask(_mm256_movemask_pd((__m256d)c));
  else if constexpr (sizeof(I) == 32 && sizeof(c[0]) == 4) return Mask(_mm256_movemask_ps((__m256)c));
  else if constexpr (sizeof(I) == 16 && sizeof(c[0]) == 4) return Mask(_mm_movemask_ps((__m128)c));
#endif
  Mask m = 0;
  for (std::size_t l = 0; l < sizeof(I) / sizeof(c[0]); ++l)
    if (c[l]) m |= Mask(1) << l;
  return m;
}

// c - a b rounded once, lane by lane (an FMA where the instruction set has one).
template <class V>
inline V fnmadd(V a, V b, V c) {
#if defined(__AVX512F__)
  if constexpr (sizeof(a[0]) == 8) return (V)_mm512_fnmadd_pd((__m512d)a, (__m512d)b, (__m512d)c);
  else return (V)_mm512_fnmadd_ps((__m512)a, (__m512)b, (__m512)c);
#elif defined(__FMA__)
  if constexpr (sizeof(a[0]) == 8) return (V)_mm256_fnmadd_pd((__m256d)a, (__m256d)b, (__m256d)c);
  else return (V)_mm256_fnmadd_ps((__m256)a, (__m256)b, (__m256)c);
#else
  V r;
  for (std::size_t l = 0; l < sizeof(V) / sizeof(a[0]); ++l) r[l] = std::fma(-a[l], b[l], c[l]);
  return r;
#endif
}

// |x| (clears the sign bit).
template <class V>
inline V vabs(V x) {
  using I = typename SimdTypes<ScalarOf<V>>::I;
  const ScalarOf<V> mz = -ScalarOf<V>(0);
  return (V)((I)x & ~(I)splat<V>(mz));
}

#if defined(__AVX512F__)
// m ? a : b, lane by lane.
inline gwot_vd select(Mask m, gwot_vd a, gwot_vd b) { return _mm512_mask_blend_pd(__mmask8(m), b, a); }
inline gwot_vf select(Mask m, gwot_vf a, gwot_vf b) { return _mm512_mask_blend_ps(__mmask16(m), b, a); }
// m ? n / d : old (one masked division).
inline gwot_vd select_div(Mask m, gwot_vd n, gwot_vd d, gwot_vd old) {
  return _mm512_mask_div_pd(old, __mmask8(m), n, d);
}
inline gwot_vf select_div(Mask m, gwot_vf n, gwot_vf d, gwot_vf old) {
  return _mm512_mask_div_ps(old, __mmask16(m), n, d);
}
// Lanes where a > b (false when either is NaN).
inline Mask greater(gwot_vd a, gwot_vd b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
inline Mask greater(gwot_vf a, gwot_vf b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ); }
// Lanes where a <= b (false when either is NaN).
inline Mask at_most(gwot_vd a, gwot_vd b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
inline Mask at_most(gwot_vf a, gwot_vf b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); }
// Lanes where x == 0 (false for NaN).
inline Mask is_zero(gwot_vd x) { return _mm512_cmp_pd_mask(x, _mm512_setzero_pd(), _CMP_EQ_OQ); }
inline Mask is_zero(gwot_vf x) { return _mm512_cmp_ps_mask(x, _mm512_setzero_ps(), _CMP_EQ_OQ); }
// std::min(a, b) lane by lane: (b < a) ? b : a (a when either is NaN).
inline gwot_vd vmin(gwot_vd a, gwot_vd b) { return _mm512_min_pd(b, a); }
inline gwot_vf vmin(gwot_vf a, gwot_vf b) { return _mm512_min_ps(b, a); }
#else
template <class V>
inline V select(Mask m, V a, V b) {
  using I = typename SimdTypes<ScalarOf<V>>::I;
  const I k = lane_bits<V>(m);
  return (V)(((I)a & k) | ((I)b & ~k));
}
template <class V>
inline V select_div(Mask m, V n, V d, V old) {
  return select(m, V(n / d), old);
}
template <class V>
inline Mask greater(V a, V b) {
  return bits_of(a > b);
}
template <class V>
inline Mask at_most(V a, V b) {
  return bits_of(a <= b);
}
template <class V>
inline Mask is_zero(V x) {
  return bits_of(x == splat<V>(0));
}
template <class V>
inline V vmin(V a, V b) {
  using I = typename SimdTypes<ScalarOf<V>>::I;
  const I k = b < a;
  return (V)(((I)b & k) | ((I)a & ~k));
}
#endif

// exp, lane by lane, within 1 ulp: x = n ln2 + r with n = round(x / ln2), |r| <= ln2 / 2
// (Cody-Waite two-part ln2), exp(r) by a polynomial (double: a degree-11 Chebyshev fit on
// [-ln2/2, ln2/2], relative error 4e-18; float: Cephes' expf polynomial), times 2^n, rounded
// once: underflow gives subnormals or 0, overflow inf. No division (Eigen's double exp has
// one). x is first clamped to [-746, 710] (double) or [-105, 89] (float), beyond which exp is
// 0 or inf; NaN passes through: exp(+inf) = inf, exp(-inf) = 0, exp(NaN) = NaN.
struct ExpConstants {
  static constexpr double d_lo = -746.0, d_hi = 710.0, f_lo = -105.0, f_hi = 89.0;
  static constexpr double d_ln2_hi = 6.93147180369123816490e-01, d_ln2_lo = 1.90821492927058770002e-10;
  static constexpr float f_ln2_hi = 0.693359375f, f_ln2_lo = -2.12194440e-4f;
  static constexpr double d_poly[12] = {2.5110037605963777e-08, 2.763263963904103e-07, 2.755724091857897e-06,
                                        2.4801485482328494e-05, 0.00019841269890047113, 0.0013888888952314775,
                                        0.008333333333319601,   0.0416666666664881,     0.1666666666666668,
                                        0.5000000000000019,     1.0,                    1.0};
  static constexpr float f_poly[6] = {1.9875691500e-4f, 1.3981999507e-3f, 8.3334519073e-3f,
                                      4.1665795894e-2f, 1.6666665459e-1f, 5.0000001201e-1f};
};
#if defined(__AVX512F__)
// n by vroundscale, 2^n by vscalef.
inline gwot_vd vexp(gwot_vd x0) {
  using C = ExpConstants;
  const __m512d x = _mm512_min_pd(_mm512_set1_pd(C::d_hi), _mm512_max_pd(_mm512_set1_pd(C::d_lo), x0));
  const __m512d n = _mm512_roundscale_pd(_mm512_mul_pd(x, _mm512_set1_pd(1.4426950408889634074)),
                                         _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512d r = _mm512_fnmadd_pd(n, _mm512_set1_pd(C::d_ln2_hi), x);
  r = _mm512_fnmadd_pd(n, _mm512_set1_pd(C::d_ln2_lo), r);
  __m512d p = _mm512_set1_pd(C::d_poly[0]);
  for (int k = 1; k < 12; ++k) p = _mm512_fmadd_pd(p, r, _mm512_set1_pd(C::d_poly[k]));
  return _mm512_scalef_pd(p, n);
}
inline gwot_vf vexp(gwot_vf x0) {
  using C = ExpConstants;
  const __m512 x = _mm512_min_ps(_mm512_set1_ps(float(C::f_hi)), _mm512_max_ps(_mm512_set1_ps(float(C::f_lo)), x0));
  const __m512 n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512 r = _mm512_fnmadd_ps(n, _mm512_set1_ps(C::f_ln2_hi), x);
  r = _mm512_fnmadd_ps(n, _mm512_set1_ps(C::f_ln2_lo), r);
  __m512 p = _mm512_set1_ps(C::f_poly[0]);
  for (int k = 1; k < 6; ++k) p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(C::f_poly[k]));
  p = _mm512_fmadd_ps(p, _mm512_mul_ps(r, r), _mm512_add_ps(r, _mm512_set1_ps(1.0f)));
  return _mm512_scalef_ps(p, n);
}
#else
// n by adding and subtracting 1.5 2^52 (2^23), 2^n as the product of two powers of two built
// from their exponent bits (each factor stays normal; the product rounds once).
template <class V>
inline V vexp(const V& x0) {
  using S = ScalarOf<V>;
  using I = typename SimdTypes<S>::I;
  using C = ExpConstants;
  constexpr bool dbl = sizeof(S) == 8;
  const V lo = splat<V>(S(dbl ? C::d_lo : C::f_lo)), hi = splat<V>(S(dbl ? C::d_hi : C::f_hi));
  const I below = x0 < lo;
  V x = (V)(((I)lo & below) | ((I)x0 & ~below));
  const I above = x > hi;
  x = (V)(((I)hi & above) | ((I)x & ~above));
  const S shifter = dbl ? S(6755399441055744.0) : S(12582912.0f);
  const V t = x * S(1.4426950408889634074) + shifter;  // n + shifter, exactly
  const V n = t - shifter;
  V r = x - n * S(dbl ? C::d_ln2_hi : C::f_ln2_hi);
  r = r - n * S(dbl ? C::d_ln2_lo : C::f_ln2_lo);
  V p;
  if constexpr (dbl) {
    p = splat<V>(C::d_poly[0]);
    for (int k = 1; k < 12; ++k) p = p * r + C::d_poly[k];
  } else {
    p = splat<V>(C::f_poly[0]);
    for (int k = 1; k < 6; ++k) p = p * r + C::f_poly[k];
    p = p * (r * r) + (r + S(1));
  }
  // n as an integer: the low bits of t's representation (n + 1.5 2^52 has n in its mantissa),
  // without a double -> int64 conversion (AVX2 has none: it would take one lane at a time).
  const I ni = (I)t - (I)splat<V>(shifter);
  const I n1 = ni >> 1, n2 = ni - n1;
  constexpr int mant = dbl ? 52 : 23, bias = dbl ? 1023 : 127;
  const V f1 = (V)((n1 + bias) << mant), f2 = (V)((n2 + bias) << mant);
  return p * f1 * f2;
}
#endif

inline int lane_count(Mask m) { return std::popcount(m); }

// Per-lane integers (iteration counters): m ? a : b, the lanes where x >= t, and x + 1 in
// the lanes of m.
#if defined(__AVX512F__) && defined(__AVX512VL__)
inline gwot_vdi int_select(Mask m, gwot_vdi a, gwot_vdi b) {
  return (gwot_vdi)_mm256_mask_blend_epi32(__mmask8(m), (__m256i)b, (__m256i)a);
}
inline gwot_vi int_select(Mask m, gwot_vi a, gwot_vi b) {
  return (gwot_vi)_mm512_mask_blend_epi32(__mmask16(m), (__m512i)b, (__m512i)a);
}
inline Mask int_at_least(gwot_vdi x, int t) { return _mm256_cmpge_epi32_mask((__m256i)x, _mm256_set1_epi32(t)); }
inline Mask int_at_least(gwot_vi x, int t) { return _mm512_cmpge_epi32_mask((__m512i)x, _mm512_set1_epi32(t)); }
#else
template <class IV>
inline IV int_select(Mask m, IV a, IV b) {
  IV bit, mm;
  for (std::size_t l = 0; l < sizeof(IV) / sizeof(int); ++l) {
    bit[l] = int(1u << l);
    mm[l] = int(m);
  }
  const IV k = (mm & bit) != 0;
  return (a & k) | (b & ~k);
}
template <class IV>
inline Mask int_at_least(IV x, int t) {
  return bits_of(x >= (IV{} + t));
}
#endif
template <class IV>
inline IV int_increment(Mask m, IV x) {
  return int_select(m, IV(x + 1), x);
}

// For its lifetime, makes this thread flush subnormal results to zero and read subnormal
// operands as zero (x86 MXCSR FTZ and DAZ; elsewhere it does nothing), then restores the
// caller's mode. Proximal plans drive the entries off the optimal support towards 0
// geometrically (a factor exp(-dL / beta) per outer iteration), through the subnormal range
// (below 1.2e-38 in float, 2.2e-308 in double), where some CPUs take a slow path for every
// operation on them; those entries then count as 0, which they round to in any sum with the
// plan's other entries.
struct FlushSubnormals {
#if defined(__SSE2__)
  unsigned saved = _mm_getcsr();
  FlushSubnormals() { _mm_setcsr(saved | 0x8040u); }
  ~FlushSubnormals() { _mm_setcsr(saved); }
#endif
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;
};

}  // namespace
}  // namespace gwot
