// Fixed-sequence vector math for the channel kernel (channel_kernel.cc).
//
// A Pack<T, K> is K GCC vector-extension registers of eight 64-bit lanes; each operator applies
// one IEEE-754 operation to every lane, in an order fixed by this source and not by the
// optimiser. Compiled without -ffast-math and with -ffp-contract=off (no fused multiply-add),
// the results are bit-identical at -O0, -O3 and under the sanitizers, and the same code
// compiles to SSE2 pairs in the portable build. K > 1 interleaves K independent dependency
// chains in program order: the polynomials below are long serial chains (~200 cycles per
// link group), and one chain per group left the out-of-order window two groups deep.
//
// Error bounds (u = 2^-53 = 1.11e-16; proofs in the comments of each function, checked against
// long double in channel_kernel_test.cc):
//   Log2(x), x positive normal:   |error| <= 1.8e-14 + 2.3e-16 |log2 x|   (absolute)
//   Exp2(y), -1022 <= y <= 1023:   relative error <= 1.0e-15 (y outside: clamped to that range)
//   Atan(t), finite t:             relative error <= 4e-16 (Cephes's rational approximation)
// so a received power 2^(c - alpha/2 log2(d^2 + h^2)) is within 2.5e-14 relative for
// d^2 + h^2 < 2^40 (d < 1000 km) and alpha <= 4.
#ifndef FWUAV_MODEL_SIMD_MATH_H_
#define FWUAV_MODEL_SIMD_MATH_H_

#if defined(__AVX512F__) || defined(__AVX512DQ__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

// 64-byte vector arguments change the calling convention where AVX-512 is not enabled; every
// function here is inlined, so no such call exists.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fwuav::simd {

#define FWUAV_SIMD_INLINE inline __attribute__((always_inline))
#define FWUAV_SIMD_LAMBDA_INLINE __attribute__((always_inline))

inline constexpr std::size_t kVectorLanes = 8;  // of 64-bit values; 16 of 32-bit values
using F64 = double __attribute__((vector_size(64)));
using I64 = std::int64_t __attribute__((vector_size(64)));
using U64 = std::uint64_t __attribute__((vector_size(64)));
using F32 = float __attribute__((vector_size(64)));
using I32 = std::int32_t __attribute__((vector_size(64)));
using U32 = std::uint32_t __attribute__((vector_size(64)));
using F32x8 = float __attribute__((vector_size(32)));
using I32x8 = std::int32_t __attribute__((vector_size(32)));

// K vectors: K * 8 lanes. Lanes are reached only through memory (Load/Store below), so that
// the registers of a Pack never need to live on the stack.
template <typename V, std::size_t K>
struct Pack {
  static constexpr std::size_t kLanes = K * kVectorLanes;
  V v[K];
};

template <typename S>
concept Scalar = std::is_arithmetic_v<S>;

#define FWUAV_SIMD_BINARY(op)                                                    \
  template <typename V, std::size_t K>                                           \
  FWUAV_SIMD_INLINE auto operator op(const Pack<V, K>& a, const Pack<V, K>& b) { \
    Pack<decltype(a.v[0] op b.v[0]), K> r;                                       \
    for (std::size_t k = 0; k < K; ++k) r.v[k] = a.v[k] op b.v[k];               \
    return r;                                                                    \
  }                                                                              \
  template <typename V, std::size_t K, Scalar S>                                 \
  FWUAV_SIMD_INLINE auto operator op(const Pack<V, K>& a, S b) {                 \
    using E = std::remove_cvref_t<decltype(a.v[0][0])>;                          \
    Pack<decltype(a.v[0] op static_cast<E>(b)), K> r;                            \
    for (std::size_t k = 0; k < K; ++k) r.v[k] = a.v[k] op static_cast<E>(b);    \
    return r;                                                                    \
  }                                                                              \
  template <typename V, std::size_t K, Scalar S>                                 \
  FWUAV_SIMD_INLINE auto operator op(S a, const Pack<V, K>& b) {                 \
    using E = std::remove_cvref_t<decltype(b.v[0][0])>;                          \
    Pack<decltype(static_cast<E>(a) op b.v[0]), K> r;                            \
    for (std::size_t k = 0; k < K; ++k) r.v[k] = static_cast<E>(a) op b.v[k];    \
    return r;                                                                    \
  }
FWUAV_SIMD_BINARY(+)
FWUAV_SIMD_BINARY(-)
FWUAV_SIMD_BINARY(*)
FWUAV_SIMD_BINARY(/)
FWUAV_SIMD_BINARY(&)
FWUAV_SIMD_BINARY(|)
FWUAV_SIMD_BINARY(<<)
FWUAV_SIMD_BINARY(>>)
FWUAV_SIMD_BINARY(<)
FWUAV_SIMD_BINARY(>)
#undef FWUAV_SIMD_BINARY

template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> operator-(const Pack<V, K>& a) {
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = -a.v[k];
  return r;
}

template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Splat(std::remove_cvref_t<decltype(V{}[0])> x) {
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) {
    if constexpr (sizeof(x) == 8) {
      r.v[k] = V{x, x, x, x, x, x, x, x};
    } else {
      r.v[k] = V{x, x, x, x, x, x, x, x, x, x, x, x, x, x, x, x};
    }
  }
  return r;
}

// mask ? a : b per lane (mask lanes all ones or zero, from a comparison).
template <typename M, typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Select(const Pack<M, K>& mask, const Pack<V, K>& a,
                                    const Pack<V, K>& b) {
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = mask.v[k] ? a.v[k] : b.v[k];
  return r;
}

// Bit reinterpretation.
template <typename To, typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<To, K> BitCast(const Pack<V, K>& a) {
  static_assert(sizeof(To) == sizeof(V));
  Pack<To, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = reinterpret_cast<To>(a.v[k]);
  return r;
}

template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F64, K> ToDouble(const Pack<I64, K>& a) {
  Pack<F64, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = __builtin_convertvector(a.v[k], F64);
  return r;
}
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F32, K> ToFloat(const Pack<I32, K>& a) {
  Pack<F32, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = __builtin_convertvector(a.v[k], F32);
  return r;
}
// Doubles to floats (round to nearest), lanes in order: 2K vectors of 8 into K of 16.
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F32, K / 2> ToFloat(const Pack<F64, K>& a) {
  static_assert(K % 2 == 0);
  Pack<F32, K / 2> r;
  for (std::size_t k = 0; k < K / 2; ++k) {
#if defined(__AVX512DQ__)
    // (The zero-masked forms: GCC 12 warns about the undefined source of the plain ones.)
    const F32x8 lo =
        reinterpret_cast<F32x8>(_mm512_maskz_cvtpd_ps(0xff, reinterpret_cast<__m512d>(a.v[2 * k])));
    const F32x8 hi = reinterpret_cast<F32x8>(
        _mm512_maskz_cvtpd_ps(0xff, reinterpret_cast<__m512d>(a.v[2 * k + 1])));
    r.v[k] = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
#else
    const F32x8 lo = __builtin_convertvector(a.v[2 * k], F32x8);
    const F32x8 hi = __builtin_convertvector(a.v[2 * k + 1], F32x8);
    r.v[k] = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
#endif
  }
  return r;
}
// Floats to doubles (exact), lanes in order.
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F64, 2 * K> ToDouble(const Pack<F32, K>& a) {
  Pack<F64, 2 * K> r;
  for (std::size_t k = 0; k < K; ++k) {
#if defined(__AVX512DQ__)
    const F32x8 lo = __builtin_shufflevector(a.v[k], a.v[k], 0, 1, 2, 3, 4, 5, 6, 7);
    const F32x8 hi = __builtin_shufflevector(a.v[k], a.v[k], 8, 9, 10, 11, 12, 13, 14, 15);
    r.v[2 * k] = reinterpret_cast<F64>(_mm512_maskz_cvtps_pd(0xff, reinterpret_cast<__m256>(lo)));
    r.v[2 * k + 1] =
        reinterpret_cast<F64>(_mm512_maskz_cvtps_pd(0xff, reinterpret_cast<__m256>(hi)));
#else
    const F32x8 lo = __builtin_shufflevector(a.v[k], a.v[k], 0, 1, 2, 3, 4, 5, 6, 7);
    const F32x8 hi = __builtin_shufflevector(a.v[k], a.v[k], 8, 9, 10, 11, 12, 13, 14, 15);
    r.v[2 * k] = __builtin_convertvector(lo, F64);
    r.v[2 * k + 1] = __builtin_convertvector(hi, F64);
#endif
  }
  return r;
}

// min(a, b) = a < b ? a : b per lane.
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F64, K> Min(const Pack<F64, K>& a, const Pack<F64, K>& b) {
  Pack<F64, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = a.v[k] < b.v[k] ? a.v[k] : b.v[k];
  return r;
}

// True if a < b in any lane. Only decides whether to skip work whose result would be
// discarded, so it never changes a value.
template <std::size_t K>
FWUAV_SIMD_INLINE bool AnyLess(const Pack<F64, K>& a, double b) {
#if defined(__AVX512F__)
  unsigned any = 0;
  const __m512d bv = _mm512_set1_pd(b);
  for (std::size_t k = 0; k < K; ++k) {
    any |= _mm512_cmp_pd_mask(reinterpret_cast<__m512d>(a.v[k]), bv, _CMP_LT_OQ);
  }
  return any != 0;
#else
  I64 any = a.v[0] < b;
  for (std::size_t k = 1; k < K; ++k) any |= a.v[k] < b;
  for (std::size_t l = 1; l < kVectorLanes; ++l) any[0] |= any[l];
  return any[0] != 0;
#endif
}

template <typename V, std::size_t K, typename E>
FWUAV_SIMD_INLINE Pack<V, K> Load(const E* p) {
  static_assert(sizeof(E) * kVectorLanes == sizeof(V));
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) std::memcpy(&r.v[k], p + k * kVectorLanes, sizeof(V));
  return r;
}
template <typename V, std::size_t K, typename E>
FWUAV_SIMD_INLINE void Store(E* p, const Pack<V, K>& a) {
  static_assert(sizeof(E) * kVectorLanes == sizeof(V));
  for (std::size_t k = 0; k < K; ++k) std::memcpy(p + k * kVectorLanes, &a.v[k], sizeof(V));
}
// The first `lanes` values from p, the others `pad`: a masked tail.
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F64, K> LoadPartial(const double* p, std::size_t lanes, double pad) {
  double buffer[K * kVectorLanes];
  for (std::size_t l = 0; l < K * kVectorLanes; ++l) buffer[l] = l < lanes ? p[l] : pad;
  return Load<F64, K>(buffer);
}
template <typename V, std::size_t K, typename E>
FWUAV_SIMD_INLINE void StorePartial(E* p, const Pack<V, K>& a, std::size_t lanes) {
  E buffer[K * kVectorLanes];
  Store(buffer, a);
  for (std::size_t l = 0; l < lanes; ++l) p[l] = buffer[l];
}

// Correctly rounded per lane (IEEE-754 sqrt), so however it is compiled it gives one result.
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F64, K> Sqrt(const Pack<F64, K>& x) {
#if defined(__AVX512F__)
  Pack<F64, K> r;
  for (std::size_t k = 0; k < K; ++k) {
    r.v[k] = reinterpret_cast<F64>(_mm512_maskz_sqrt_pd(0xff, reinterpret_cast<__m512d>(x.v[k])));
  }
  return r;
#else
  double buffer[K * kVectorLanes];
  Store(buffer, x);
  for (double& b : buffer) b = __builtin_sqrt(b);
  return Load<F64, K>(buffer);
#endif
}

// log2(x) for positive normal x, in two parts: log2 x = k + ln_z * log2(e).
// x = 2^k z with z in [sqrt(1/2), sqrt(2)) (exponent split as in musl's log), then
//   ln z = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...),  s = (z - 1)/(z + 1),  |s| <= 0.17158,
// summed to s^15: the remainder is <= 2 |s|^17 / 17 / (1 - s^2) = 1.17e-14 at the ends of the
// range and falls as |s|^17 inside. z - 1 is exact (Sterbenz), z + 1 and the division round once
// each; the polynomial in w = s^2 <= 0.0294 has positive terms only, so its Estrin evaluation
// (for a short dependency chain) adds < 3u: |ln_z - ln z| <= 1.17e-14 + 6u |ln z|, |ln z| <=
// 0.347.
template <std::size_t K>
FWUAV_SIMD_INLINE void Log2Parts(const Pack<F64, K>& x, Pack<F64, K>& k, Pack<F64, K>& ln_z) {
  constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;
  constexpr std::uint64_t kExponentMask = 0xfff0000000000000ULL;
  const Pack<U64, K> ix = BitCast<U64>(x);
  const Pack<U64, K> tmp = ix - kSqrtHalfBits;
  k = ToDouble(BitCast<I64>(tmp) >> 52);  // arithmetic shift: floor of the exponent
  const Pack<F64, K> z = BitCast<F64>(ix - (tmp & kExponentMask));
  const Pack<F64, K> s = (z - 1.0) / (z + 1.0);
  const Pack<F64, K> w = s * s;
  const Pack<F64, K> w2 = w * w;
  const Pack<F64, K> w4 = w2 * w2;
  // 2/(2i+1), i = 0..7, correctly rounded.
  const Pack<F64, K> a0 = w * 0x1.5555555555555p-1 + 0x1.0000000000000p+1;
  const Pack<F64, K> a1 = w * 0x1.2492492492492p-2 + 0x1.999999999999ap-2;
  const Pack<F64, K> a2 = w * 0x1.745d1745d1746p-3 + 0x1.c71c71c71c71cp-3;
  const Pack<F64, K> a3 = w * 0x1.1111111111111p-3 + 0x1.3b13b13b13b14p-3;
  const Pack<F64, K> b0 = a1 * w2 + a0;
  const Pack<F64, K> b1 = a3 * w2 + a2;
  ln_z = s * (b1 * w4 + b0);
}

// |Log2(x) - log2 x| <= 1.7e-14 + 2.3e-16 + u |log2 x| (1.44 times the bound of Log2Parts plus
// the final rounding).
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F64, K> Log2(const Pack<F64, K>& x) {
  Pack<F64, K> k, ln_z;
  Log2Parts(x, k, ln_z);
  return k + ln_z * 0x1.71547652b82fep+0;  // log2(e)
}

// 2^y, the power of two clamped to 2^-1022 .. 2^1023 (received powers and rates are far inside).
// y = n + f with n = round(y) (by adding 1.5 * 2^52), f = y - n exact, |f| <= 1/2; then
//   2^f = sum_k (f ln 2)^k / k!,  k = 0..12,
// with the coefficients (ln 2)^k / k! correctly rounded: the remainder is <= e^0.3466 0.3466^13
// / 13! = 2.4e-16; the Estrin evaluation (alternating terms for f < 0, the largest 1 + f ln 2
// >= 0.65) adds < 6u relative; scaling by 2^n (built from n's bits) is exact. Relative error
// <= 2.4e-16 + 6u < 1.0e-15 for -1022 <= y <= 1023.
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F64, K> Exp2(const Pack<F64, K>& y) {
  constexpr double kShifter = 0x1.8p52;
  const Pack<F64, K> t = y + kShifter;
  const Pack<F64, K> f = y - (t - kShifter);
  const Pack<F64, K> f2 = f * f;
  const Pack<F64, K> f4 = f2 * f2;
  const Pack<F64, K> f8 = f4 * f4;
  const Pack<F64, K> a0 = f * 0x1.62e42fefa39efp-1 + 0x1.0000000000000p+0;
  const Pack<F64, K> a1 = f * 0x1.c6b08d704a0c0p-5 + 0x1.ebfbdff82c58fp-3;
  const Pack<F64, K> a2 = f * 0x1.5d87fe78a6731p-10 + 0x1.3b2ab6fba4e77p-7;
  const Pack<F64, K> a3 = f * 0x1.ffcbfc588b0c7p-17 + 0x1.430912f86c787p-13;
  const Pack<F64, K> a4 = f * 0x1.b5253d395e7c4p-24 + 0x1.62c0223a5c824p-20;
  const Pack<F64, K> a5 = f * 0x1.e8cac7351bb25p-32 + 0x1.e4cf5158b8ecap-28;
  const Pack<F64, K> b0 = a1 * f2 + a0;
  const Pack<F64, K> b1 = a3 * f2 + a2;
  const Pack<F64, K> b2 = a5 * f2 + a4;
  const Pack<F64, K> c0 = b1 * f4 + b0;
  const Pack<F64, K> c1 = f4 * 0x1.c3bd650fc2986p-36 + b2;
  const Pack<F64, K> p = c1 * f8 + c0;
  // The low bits of t hold n (two's complement); clamped, (n + 1023) << 52 is the bit pattern
  // of 2^n.
  Pack<I64, K> n = BitCast<I64>(t) - static_cast<std::int64_t>(0x4338000000000000);
  for (std::size_t v = 0; v < K; ++v) {
    n.v[v] = n.v[v] < -1022 ? -1022 : n.v[v];
    n.v[v] = n.v[v] > 1023 ? 1023 : n.v[v];
  }
  return p * BitCast<F64>((n + 1023) << 52);
}

// atan(t) in radians, Cephes's atan (S. L. Moshier, Cephes Math Library): reduction to
// |x| <= 0.66 by atan t = pi/2 + atan(-1/t) (t > tan 3pi/8) or pi/4 + atan((t-1)/(t+1))
// (t > 0.66), then x + x^3 P(x^2)/Q(x^2) with Cephes's degree-4/5 coefficients (their own
// error < 2.6e-18 on |x| <= 0.66, checked with 50-digit arithmetic; Cephes documents 1.8e-16
// peak relative error for the whole function). Odd: the sign is restored at the end.
template <std::size_t K>
FWUAV_SIMD_INLINE Pack<F64, K> Atan(const Pack<F64, K>& t) {
  using P = Pack<F64, K>;
  constexpr double kTan3Pi8 = 2.41421356237309504880;
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
  const auto negative = t < 0.0;
  const P a = Select(negative, -t, t);
  const auto big = a > kTan3Pi8;
  const auto mid = a > 0.66;  // (and not big)
  const P zero = Splat<F64, K>(0.0), one = Splat<F64, K>(1.0);
  const P num = Select(big, -one, Select(mid, a - 1.0, a));
  const P den = Select(big, a, Select(mid, a + 1.0, one));
  const P x = num / den;
  const P base = Select(big, Splat<F64, K>(1.57079632679489661923),
                        Select(mid, Splat<F64, K>(0.78539816339744830962), zero));
  const P more =
      Select(big, Splat<F64, K>(kMoreBits), Select(mid, Splat<F64, K>(0.5 * kMoreBits), zero));
  const P z = x * x;
  P p = z * -8.750608600031904122785e-1 + -1.615753718733365076637e1;
  p = p * z + -7.500855792314704667340e1;
  p = p * z + -1.228866684490136173410e2;
  p = p * z + -6.485021904942025371773e1;
  P q = z + 2.485846490142306297962e1;
  q = q * z + 1.650270098316988542046e2;
  q = q * z + 4.328810604912902668951e2;
  q = q * z + 4.853903996359136964868e2;
  q = q * z + 1.945506571482613964425e2;
  const P r = base + ((x * (z * p / q) + x) + more);
  return Select(negative, -r, r);
}

}  // namespace fwuav::simd

#pragma GCC diagnostic pop

#endif  // FWUAV_MODEL_SIMD_MATH_H_
