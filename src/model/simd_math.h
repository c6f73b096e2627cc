// Fixed-sequence vector math for the channel kernel (channel_kernel.cc), on the packs of
// simd_pack.h: width conversions, a fused multiply-add, log2, atan and 2^x.
//
// Each function applies IEEE-754 operations to every lane in an order fixed by this source
// (simd_pack.h: no fast-math, no contraction), so the results are bit-identical at -O0, -O3 and
// under the sanitizers; the AVX-512 and FMA intrinsics below (conversions, fma) are single IEEE
// operations with the same results as their generic fallbacks, which the portable build uses.
//
// Error bounds (u = 2^-53; proofs in the comments of each function, checked against long double
// in channel_kernel_test.cc):
//   Log2(x), x positive normal:  |error| <= 1.72e-14 + 2u |log2 x|   (absolute)
//   Atan(t), finite t:            relative error <= 4e-16 (Cephes's rational approximation)
//   Exp2(x), |x| <= 1022:          relative error <= 4u = 4.4e-16 (Taylor to degree 13)
//
// Every function is a template over the register type V as well as K (the kernels use F64N,
// simd_pack.h); the lane width changes no per-lane operation, so it changes no result.
#ifndef FWUAV_MODEL_SIMD_MATH_H_
#define FWUAV_MODEL_SIMD_MATH_H_

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "model/simd_pack.h"

// 64-byte vector arguments change the calling convention where AVX-512 is not enabled; every
// function here is inlined, so no such call exists.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fwuav::simd {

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
#if defined(__AVX512F__)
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
#if defined(__AVX512F__)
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

// The same conversions for registers of any width (lanes in order; 64 bytes: the functions
// above). Narrow: doubles to floats, 2K registers into K of the same size; Widen: back (exact);
// IntToFloat: 32-bit integers to floats (exact below 2^24). One IEEE operation per lane, so the
// width changes no value.
template <std::size_t kOffset, std::size_t... I>
constexpr std::index_sequence<(kOffset + I)...> OffsetSequence(std::index_sequence<I...>) {
  return {};
}
template <typename H, std::size_t... I>
FWUAV_SIMD_INLINE auto Concat(H lo, H hi, std::index_sequence<I...>) {
  return __builtin_shufflevector(lo, hi, I...);
}
template <typename W, std::size_t... I>
FWUAV_SIMD_INLINE auto Part(W w, std::index_sequence<I...>) {
  return __builtin_shufflevector(w, w, I...);
}
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<F32Of<V>, K / 2> Narrow(const Pack<V, K>& a) {
  if constexpr (sizeof(V) == 64) {
    return ToFloat(a);
  } else {
    static_assert(K % 2 == 0);
    constexpr std::size_t kHalf = sizeof(V) / 8;  // floats per converted register
    Pack<F32Of<V>, K / 2> r;
    for (std::size_t k = 0; k < K / 2; ++k) {
      const F32HOf<V> lo = __builtin_convertvector(a.v[2 * k], F32HOf<V>);
      const F32HOf<V> hi = __builtin_convertvector(a.v[2 * k + 1], F32HOf<V>);
      r.v[k] = Concat(lo, hi, std::make_index_sequence<2 * kHalf>{});
    }
    return r;
  }
}
template <typename W, std::size_t K>
FWUAV_SIMD_INLINE Pack<F64Of<W>, 2 * K> Widen(const Pack<W, K>& a) {
  if constexpr (sizeof(W) == 64) {
    return ToDouble(a);
  } else {
    constexpr std::size_t kHalf = sizeof(W) / 8;  // doubles per register
    Pack<F64Of<W>, 2 * K> r;
    for (std::size_t k = 0; k < K; ++k) {
      const F32HOf<W> lo = Part(a.v[k], std::make_index_sequence<kHalf>{});
      const F32HOf<W> hi = Part(a.v[k], OffsetSequence<kHalf>(std::make_index_sequence<kHalf>{}));
      r.v[2 * k] = __builtin_convertvector(lo, F64Of<W>);
      r.v[2 * k + 1] = __builtin_convertvector(hi, F64Of<W>);
    }
    return r;
  }
}
template <typename VI, std::size_t K>
FWUAV_SIMD_INLINE Pack<F32Of<VI>, K> IntToFloat(const Pack<VI, K>& a) {
  Pack<F32Of<VI>, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = __builtin_convertvector(a.v[k], F32Of<VI>);
  return r;
}

// a * b + c rounded once per lane (IEEE-754 fusedMultiplyAdd): the FMA instruction where the
// build has it, else the C library's fma (also correctly rounded), so every build gives the same
// bits. Only the functions that spell it out use it (the project compiles with
// -ffp-contract=off: no multiply-add is fused behind the source's back).
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Fma(const Pack<V, K>& a, const Pack<V, K>& b, const Pack<V, K>& c) {
  using E = std::remove_cvref_t<decltype(V{}[0])>;
  [[maybe_unused]] constexpr bool kFloat = std::is_same_v<E, float>;
  Pack<V, K> r;
#if defined(__AVX512F__)
  if constexpr (sizeof(V) == 64) {
    for (std::size_t k = 0; k < K; ++k) {
      if constexpr (kFloat) {
        r.v[k] = reinterpret_cast<V>(_mm512_fmadd_ps(reinterpret_cast<__m512>(a.v[k]),
                                                     reinterpret_cast<__m512>(b.v[k]),
                                                     reinterpret_cast<__m512>(c.v[k])));
      } else {
        r.v[k] = reinterpret_cast<V>(_mm512_fmadd_pd(reinterpret_cast<__m512d>(a.v[k]),
                                                     reinterpret_cast<__m512d>(b.v[k]),
                                                     reinterpret_cast<__m512d>(c.v[k])));
      }
    }
    return r;
  }
#endif
#if defined(__FMA__)
  if constexpr (sizeof(V) == 32) {
    for (std::size_t k = 0; k < K; ++k) {
      if constexpr (kFloat) {
        r.v[k] = reinterpret_cast<V>(_mm256_fmadd_ps(reinterpret_cast<__m256>(a.v[k]),
                                                     reinterpret_cast<__m256>(b.v[k]),
                                                     reinterpret_cast<__m256>(c.v[k])));
      } else {
        r.v[k] = reinterpret_cast<V>(_mm256_fmadd_pd(reinterpret_cast<__m256d>(a.v[k]),
                                                     reinterpret_cast<__m256d>(b.v[k]),
                                                     reinterpret_cast<__m256d>(c.v[k])));
      }
    }
    return r;
  }
#endif
  for (std::size_t k = 0; k < K; ++k) {
    for (std::size_t l = 0; l < sizeof(V) / sizeof(E); ++l) {
      r.v[k][l] = std::fma(a.v[k][l], b.v[k][l], c.v[k][l]);  // fmaf for float lanes
    }
  }
  return r;
}
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Fma(const Pack<V, K>& a, double b, double c) {
  return Fma(a, Splat<V, K>(b), Splat<V, K>(c));
}
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Fma(const Pack<V, K>& a, const Pack<V, K>& b, double c) {
  return Fma(a, b, Splat<V, K>(c));
}
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Fma(const Pack<V, K>& a, double b, const Pack<V, K>& c) {
  return Fma(a, Splat<V, K>(b), c);
}

// log2(x) for positive normal x, in two parts: log2 x = k + ln_z * log2(e).
// x = 2^k z with z in [sqrt(1/2), sqrt(2)) (exponent split as in musl's log), then
//   ln z = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...),  s = (z - 1)/(z + 1),  |s| <= 0.17158,
// summed to s^15: the remainder is <= 2 |s|^17 / 17 / (1 - s^2) = 1.17e-14 at the ends of the
// range and falls as |s|^17 inside. z - 1 is exact (Sterbenz), z + 1 and the division round once
// each; the polynomial in w = s^2 <= 0.0294 has positive terms only, so its Estrin evaluation
// (for a short dependency chain) adds < 3u: |ln_z - ln z| <= 1.17e-14 + 6u |ln z|, |ln z| <=
// 0.347.
//
// In two stages, so that callers can overlap the second stage (the polynomial) of one group with
// the first (the division) of the next: Log2Split gives k and s, Log2Finish k + ln_z log2(e).
template <std::size_t K, typename V = F64>
struct Log2Split {
  Pack<V, K> k, s;
};
// Exact conversion of integers |n| < 2^51 to double by two IEEE operations (the 1.5 * 2^52
// shifter): the values of ToDouble, without the vector int64 conversion that only AVX-512DQ has.
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> SmallToDouble(const Pack<I64Of<V>, K>& n) {
  constexpr double kShifter = 0x1.8p52;
  return BitCast<V>(n + BitCast<I64Of<V>>(Splat<V, K>(kShifter))) - kShifter;
}
// With any register but F64 (and optionally with it: kLogicalShift), the exponent comes from a
// logical shift and SmallToDouble (there is no 64-bit arithmetic shift or int64 conversion
// before AVX-512): tmp + 1024 * 2^52 does not wrap for positive normal x, so its top 12 bits
// are k + 1024, in [2, 2048], and the shifter's subtraction gives k exactly. The same values.
template <bool kLogicalShift = false, typename V, std::size_t K>
FWUAV_SIMD_INLINE Log2Split<K, V> Log2Start(const Pack<V, K>& x) {
  constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;
  constexpr std::uint64_t kExponentMask = 0xfff0000000000000ULL;
  using U = U64Of<V>;
  const Pack<U, K> ix = BitCast<U>(x);
  const Pack<U, K> tmp = ix - kSqrtHalfBits;
  const Pack<V, K> z = BitCast<V>(ix - (tmp & kExponentMask));
  if constexpr (kLogicalShift || sizeof(V) != 64) {
    constexpr double kShifter = 0x1.8p52;
    const Pack<U, K> biased = (tmp + (std::uint64_t{1024} << 52)) >> 52;
    const Pack<V, K> k =
        BitCast<V>(biased + BitCast<U>(Splat<V, K>(kShifter))) - (kShifter + 1024.0);
    return {k, (z - 1.0) / (z + 1.0)};
  } else {
    // Arithmetic shift: the floor of the exponent.
    return {ToDouble(BitCast<I64>(tmp) >> 52), (z - 1.0) / (z + 1.0)};
  }
}
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> LnZ(const Pack<V, K>& s) {
  const Pack<V, K> w = s * s;
  const Pack<V, K> w2 = w * w;
  const Pack<V, K> w4 = w2 * w2;
  // 2/(2i+1), i = 0..7, correctly rounded.
  const Pack<V, K> a0 = w * 0x1.5555555555555p-1 + 0x1.0000000000000p+1;
  const Pack<V, K> a1 = w * 0x1.2492492492492p-2 + 0x1.999999999999ap-2;
  const Pack<V, K> a2 = w * 0x1.745d1745d1746p-3 + 0x1.c71c71c71c71cp-3;
  const Pack<V, K> a3 = w * 0x1.1111111111111p-3 + 0x1.3b13b13b13b14p-3;
  const Pack<V, K> b0 = a1 * w2 + a0;
  const Pack<V, K> b1 = a3 * w2 + a2;
  return s * (b1 * w4 + b0);
}
// |Log2(x) - log2 x| <= 1.7e-14 + 2.3e-16 + u |log2 x| (1.44 times the bound of ln_z plus the
// final rounding).
template <std::size_t K, typename V>
FWUAV_SIMD_INLINE Pack<V, K> Log2Finish(const Log2Split<K, V>& split) {
  return split.k + LnZ(split.s) * 0x1.71547652b82fep+0;  // log2(e)
}
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Log2(const Pack<V, K>& x) {
  return Log2Finish(Log2Start(x));
}

// atan(t) in radians, Cephes's atan (S. L. Moshier, Cephes Math Library): reduction to
// |x| <= 0.66 by atan t = pi/2 + atan(-1/t) (t > tan 3pi/8) or pi/4 + atan((t-1)/(t+1))
// (t > 0.66), then x + x^3 P(x^2)/Q(x^2) with Cephes's degree-4/5 coefficients (their own
// error < 2.6e-18 on |x| <= 0.66, checked with 50-digit arithmetic; Cephes documents 1.8e-16
// peak relative error for the whole function). Odd: the sign is restored at the end.
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Atan(const Pack<V, K>& t) {
  using P = Pack<V, K>;
  constexpr double kTan3Pi8 = 2.41421356237309504880;
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
  const auto negative = t < 0.0;
  const P a = Select(negative, -t, t);
  const auto big = a > kTan3Pi8;
  const auto mid = a > 0.66;  // (and not big)
  const P zero = Splat<V, K>(0.0), one = Splat<V, K>(1.0);
  const P num = Select(big, -one, Select(mid, a - 1.0, a));
  const P den = Select(big, a, Select(mid, a + 1.0, one));
  const P x = num / den;
  const P base = Select(big, Splat<V, K>(1.57079632679489661923),
                        Select(mid, Splat<V, K>(0.78539816339744830962), zero));
  const P more =
      Select(big, Splat<V, K>(kMoreBits), Select(mid, Splat<V, K>(0.5 * kMoreBits), zero));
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

// Exp2's and Exp2Short's reduction: x clamped to [-1022, 1023], t = x + 1.5 * 2^52 (its low
// mantissa bits hold n + 2^51, n = round(x)) and f = x - n exact, |f| <= 1/2; Exp2Scale puts
// n + 1023 into the exponent field of 2^f's approximation q.
template <typename V, std::size_t K>
struct Exp2Parts {
  Pack<V, K> t, f;
};
inline constexpr double kExp2Shifter = 0x1.8p52;
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Exp2Parts<V, K> Exp2Reduce(const Pack<V, K>& x_in) {
  const Pack<V, K> x = Min(Max(x_in, Splat<V, K>(-1022.0)), Splat<V, K>(1023.0));
  const Pack<V, K> t = x + kExp2Shifter;
  return {t, x - (t - kExp2Shifter)};
}
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Exp2Scale(const Pack<V, K>& q, const Pack<V, K>& t) {
  using I = I64Of<V>;
  const Pack<I, K> n = BitCast<I>(t) - BitCast<I>(Splat<V, K>(kExp2Shifter));
  return q * BitCast<V>((n + 1023) << 52);
}

// 2^x for finite x, saturating outside [-1022, 1023] (x is clamped to that range first, so the
// result is always a normal number). x = n + f with n = round(x) (the 1.5 * 2^52 shifter: exact
// for |x| < 2^51) and f = x - n exact, |f| <= 1/2; then 2^f = sum_k (ln 2)^k / k! f^k to degree
// 13, whose truncation is <= (ln 2 / 2)^14 / 14! / (1 - 0.35) = 6e-18 relative, and 2^n is put
// into the exponent field. The coefficients are correctly rounded (relative error <= u/2 each);
// the Estrin evaluation in w = f^2 keeps the chain short, and since every term beyond the first
// two is below 0.06 its rounding adds <= 3u relative (the sum lies in [0.70, 1.42]):
// |Exp2(x) / 2^x - 1| <= 4u = 4.4e-16 (measured 3.5u; channel_kernel_test.cc, long double).
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Exp2(const Pack<V, K>& x_in) {
  using P = Pack<V, K>;
  const auto [t, f] = Exp2Reduce(x_in);
  // (ln 2)^k / k!, k = 0..13, correctly rounded, in pairs a_i = c_2i + c_2i+1 f.
  const P w = f * f;
  const P a0 = f * 0x1.62e42fefa39efp-1 + 0x1.0000000000000p+0;
  const P a1 = f * 0x1.c6b08d704a0c0p-5 + 0x1.ebfbdff82c58fp-3;
  const P a2 = f * 0x1.5d87fe78a6731p-10 + 0x1.3b2ab6fba4e77p-7;
  const P a3 = f * 0x1.ffcbfc588b0c7p-17 + 0x1.430912f86c787p-13;
  const P a4 = f * 0x1.b5253d395e7c4p-24 + 0x1.62c0223a5c824p-20;
  const P a5 = f * 0x1.e8cac7351bb25p-32 + 0x1.e4cf5158b8ecap-28;
  const P a6 = f * 0x1.816193166d0f9p-40 + 0x1.c3bd650fc2986p-36;
  const P w2 = w * w;
  const P w4 = w2 * w2;
  const P b0 = a1 * w + a0;
  const P b1 = a3 * w + a2;
  const P b2 = a5 * w + a4;
  const P q = (a6 * w2 + b2) * w4 + (b1 * w2 + b0);
  return Exp2Scale(q, t);
}

// Shorter variants for the channel models of model.md §11, whose per-link powers need ~1e-8
// relative, not ~1e-16 (the per-episode bound is 1e-6; the full-precision functions above cost
// ~2x the operations). Same reductions, truncated series:
//
// Exp2Short(x): 2^f to degree 7 (pairs a0..a3 of Exp2's coefficients): truncation <= (ln 2 /
// 2)^8 / 8! / (1 - 0.04) = 5.4e-9 absolute, i.e. <= 7.6e-9 relative (2^f >= 2^-1/2), rounding
// < 3u: |Exp2Short(x) / 2^x - 1| <= 7.7e-9, saturating as Exp2.
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Exp2Short(const Pack<V, K>& x_in) {
  using P = Pack<V, K>;
  const auto [t, f] = Exp2Reduce(x_in);
  const P w = f * f;
  const P a0 = Fma(f, 0x1.62e42fefa39efp-1, 0x1.0000000000000p+0);
  const P a1 = Fma(f, 0x1.c6b08d704a0c0p-5, 0x1.ebfbdff82c58fp-3);
  const P a2 = Fma(f, 0x1.5d87fe78a6731p-10, 0x1.3b2ab6fba4e77p-7);
  const P a3 = Fma(f, 0x1.ffcbfc588b0c7p-17, 0x1.430912f86c787p-13);
  const P q = Fma(Fma(a3, w, a2), w * w, Fma(a1, w, a0));
  return Exp2Scale(q, t);
}
// Log2Short(x): ln z = 2 atanh(s) summed to s^9: the remainder is <= 2 |s|^11 / 11 / (1 - s^2)
// = 7.1e-10 at the ends of the range (|s| <= 0.17158), so |Log2Short(x) - log2 x| <= 1.03e-9 +
// 2u |log2 x| (times log2(e), plus Log2's rounding terms).
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Log2Short(const Pack<V, K>& x) {
  const Log2Split<K, V> split = Log2Start(x);
  const Pack<V, K> w = split.s * split.s;
  const Pack<V, K> w2 = w * w;
  // 2/(2i+1), i = 0..4, correctly rounded.
  const Pack<V, K> a0 = Fma(w, 0x1.5555555555555p-1, 0x1.0000000000000p+1);
  const Pack<V, K> a1 = Fma(w, 0x1.2492492492492p-2, 0x1.999999999999ap-2);
  const Pack<V, K> ln_z = split.s * Fma(Fma(w2, 0x1.c71c71c71c71cp-3, a1), w2, a0);
  return Fma(ln_z, Splat<V, K>(0x1.71547652b82fep+0), split.k);  // log2(e)
}

// ---- Single precision: the per-link powers of the paper kernel (channel_kernel.cc, its error
// analysis at the top) and of the §11 db-mean and power-mean kernels (channel_model_kernel.cc).
// Packs of floats (F32Of of a native register: twice the lanes of doubles).
//
// LnSplitFloat(x) for positive normal float x: x = 2^k z, k exact (a small integer as a float),
// z in [sqrt(1/2), sqrt(2)), and ln z = 2 atanh(s), s = (z - 1)/(z + 1), |s| <= 0.17158, summed
// to s^9: truncation <= 7.1e-10, rounding <= 1.73 u_f |ln z| (u_f = 2^-24).
template <typename F, std::size_t K>
struct LnSplit {
  Pack<F, K> k, ln_z;
};
template <typename F, std::size_t K>
FWUAV_SIMD_INLINE LnSplit<F, K> LnSplitFloat(const Pack<F, K>& x) {
  using U = U32WOf<F>;
  using I = I32WOf<F>;
  const Pack<U, K> ix = BitCast<U>(x);
  const Pack<U, K> tmp = ix - 0x3f3504f3u;
  const Pack<F, K> k = IntToFloat(BitCast<I>(tmp) >> 23);
  const Pack<F, K> z = BitCast<F>(ix - (tmp & 0xff800000u));
  const Pack<F, K> s = (z - 1.0f) / (z + 1.0f);
  const Pack<F, K> w = s * s;
  const Pack<F, K> w2 = w * w;
  const Pack<F, K> a0 = w * 0x1.555556p-1f + 2.0f;
  const Pack<F, K> a1 = w * 0x1.24924ap-2f + 0x1.99999ap-2f;
  return {k, s * ((w2 * 0x1.c71c72p-3f + a1) * w2 + a0)};
}

// 2^y in two steps, for y = L + small with L exact in float: RoundExponent(L) gives n1 = round(L)
// (in t1's low mantissa bits: t1 = L + 1.5 * 2^23) and L - n1 exactly; the caller adds its small
// terms to that remainder, g = y - n1 (|g| <= 1.5 or so), and Exp2FloatFinish(g, t1) = 2^(n1 +
// n2) 2^f, n2 = round(g), |f| <= 1/2, by Taylor to degree 7 in f ln 2 (truncation 7.6e-9,
// rounding 5.5 u_f relative), the exponent n1 + n2 clamped to [-126, 127] (results beyond
// saturate to normal floats).
inline constexpr float kExp2ShifterF = 0x1.8p23f;
template <typename F, std::size_t K>
struct ExponentParts {
  Pack<F, K> remainder, t1;
};
template <typename F, std::size_t K>
FWUAV_SIMD_INLINE ExponentParts<F, K> RoundExponent(const Pack<F, K>& large) {
  const Pack<F, K> t1 = large + kExp2ShifterF;
  return {large - (t1 - kExp2ShifterF), t1};
}
// 2^f for |f| <= 1/2: Taylor to degree 7 in f ln 2 (Estrin in f^2).
template <typename F, std::size_t K>
FWUAV_SIMD_INLINE Pack<F, K> Exp2PolyFloat(const Pack<F, K>& f) {
  const Pack<F, K> f2 = f * f;
  const Pack<F, K> e0 = f * 0x1.62e430p-1f + 1.0f;
  const Pack<F, K> e1 = f * 0x1.c6b08ep-5f + 0x1.ebfbe0p-3f;
  const Pack<F, K> e2 = f * 0x1.5d87fep-10f + 0x1.3b2ab6p-7f;
  const Pack<F, K> e3 = f * 0x1.ffcbfcp-17f + 0x1.430912p-13f;
  const Pack<F, K> q = (e3 * f2 + e2) * (f2 * f2) + (e1 * f2 + e0);
  return q;
}
template <typename F, std::size_t K>
FWUAV_SIMD_INLINE Pack<F, K> Exp2FloatFinish(const Pack<F, K>& g, const Pack<F, K>& t1) {
  using I = I32WOf<F>;
  constexpr std::int32_t kShifterBits = 0x4b400000;
  const Pack<F, K> t2 = g + kExp2ShifterF;
  const Pack<F, K> f = g - (t2 - kExp2ShifterF);
  const Pack<F, K> q = Exp2PolyFloat(f);
  Pack<I, K> n = (BitCast<I>(t1) - kShifterBits) + (BitCast<I>(t2) - kShifterBits);
  for (std::size_t v = 0; v < K; ++v) {
    n.v[v] = n.v[v] < -126 ? -126 : n.v[v];
    n.v[v] = n.v[v] > 127 ? 127 : n.v[v];
  }
  return q * BitCast<F>((n + 127) << 23);
}
// 2^x for |x| <= 125 (no clamp: the caller's range): x = n + f, n = round(x) (the shifter),
// f = x - n exact, |f| <= 1/2, 2^f as in Exp2FloatFinish: relative error <= 7.6e-9 + 5.5 u_f.
template <typename F, std::size_t K>
FWUAV_SIMD_INLINE Pack<F, K> Exp2Float(const Pack<F, K>& x) {
  using I = I32WOf<F>;
  constexpr std::int32_t kShifterBits = 0x4b400000;
  const Pack<F, K> t = x + kExp2ShifterF;
  const Pack<F, K> f = x - (t - kExp2ShifterF);
  const Pack<F, K> q = Exp2PolyFloat(f);
  return q * BitCast<F>(((BitCast<I>(t) - kShifterBits) + 127) << 23);
}

// atan(y / x) in [0, pi/2] for y >= 0, x > 0, with one division (Atan needs two): with m =
// min(x, y) and b = max(x, y), atan(m / b) is t = m / b itself or, for m > tan(pi/12) b, pi/6 +
// atan(t) with t = (sqrt(3) m - b) / (m + sqrt(3) b) (the tangent of the difference, from m and
// b directly); |t| <= tan(pi/12) = 0.268 either way; for y > x the result is pi/2 - atan(x / y).
// The series to t^11 (truncation <= |t|^13 / 13 = 2.8e-9). sqrt(3), pi/6 and pi/2 enter as float
// pairs hi + lo (a single float would bias every result by up to 4.4e-8 rad, pi/2's rounding), so
// the error is the operations' rounding, unbiased: |error| <= ~3 u_f pi/2 = 2.8e-7 radians.
template <typename F, std::size_t K>
FWUAV_SIMD_INLINE Pack<F, K> AtanRatioFloat(const Pack<F, K>& y, const Pack<F, K>& x) {
  using P = Pack<F, K>;
  constexpr float kTanPi12 = 0x1.126146p-2f;  // (the branch only: either side is exact)
  constexpr float kSqrt3Hi = 0x1.bb67aep+0f, kSqrt3Lo = 0x1.0b0996p-25f;
  constexpr float kPi6Hi = 0x1.0c1524p-1f, kPi6Lo = -0x1.f4a326p-27f;
  constexpr float kPi2Hi = 0x1.921fb6p+0f, kPi2Lo = -0x1.777a5cp-25f;
  const auto swap = y > x;
  const P m = Select(swap, x, y), b = Select(swap, y, x);
  const auto mid = m > b * kTanPi12;
  // (sqrt(3) m - b) / (m + sqrt(3) b) with sqrt(3) = hi + lo.
  const P num = Fma(m, Splat<F, K>(kSqrt3Lo), Fma(m, Splat<F, K>(kSqrt3Hi), -b));
  const P den = Fma(b, Splat<F, K>(kSqrt3Lo), Fma(b, Splat<F, K>(kSqrt3Hi), m));
  const P t = Select(mid, num, m) / Select(mid, den, b);
  const P z = t * t;
  P p = Fma(z, Splat<F, K>(-0x1.745d18p-4f), Splat<F, K>(0x1.c71c72p-4f));  // -1/11, 1/9
  p = Fma(p, z, Splat<F, K>(-0x1.249250p-3f));                              // -1/7
  p = Fma(p, z, Splat<F, K>(0x1.99999ap-3f));                               // 1/5
  p = Fma(p, z, Splat<F, K>(-0x1.555556p-2f));                              // -1/3
  const P a = Fma(t, p * z, t);
  const P r = Select(mid, (a + kPi6Lo) + kPi6Hi, a);
  return Select(swap, kPi2Hi + (kPi2Lo - r), r);  // lo first: it is below half an ulp of hi
}

}  // namespace fwuav::simd

#pragma GCC diagnostic pop

#endif  // FWUAV_MODEL_SIMD_MATH_H_
