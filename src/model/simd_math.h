// Fixed-sequence vector math for the channel kernel (channel_kernel.cc): eight double lanes as a
// GCC vector extension, so that every operation is one IEEE-754 operation on each lane, in an
// order fixed by this source and not by the optimiser. Compiled without -ffast-math and with
// -ffp-contract=off (no fused multiply-add), the results are bit-identical at -O0, -O3 and under
// the sanitizers, and the same code compiles to SSE2 pairs in the portable build.
//
// Error bounds (relative to the exact function; u = 2^-53 = 1.11e-16; proofs in the comments
// of each function, checked against 50-digit mpmath values in channel_kernel_test.cc):
//   Log2(x)  x positive normal: |error| <= 2.0e-16 + 2.3e-16 |log2 x|  (absolute)
//   Exp2(y)  -1022 <= y <= 1023: relative error <= 1.0e-15 (beyond: clamped to that range)
//   Atan(t)  any finite t: relative error <= 4e-16 (Cephes's rational form, ±10 documented as
//            1.8e-16 peak; checked here over [0, 1e6])
// ReceivedPowers = Exp2(c - alpha/2 Log2(d^2 + h^2)): relative error <= 1.7e-14 for
// d^2 + h^2 < 2^64 (the 2.3e-16 |log2 x| term, times alpha/2 ln 2, dominates).
#ifndef FWUAV_MODEL_SIMD_MATH_H_
#define FWUAV_MODEL_SIMD_MATH_H_

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

// 64-byte vector arguments change the calling convention where AVX-512 is not enabled; every
// function here is inlined, so no such call exists.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fwuav::simd {

inline constexpr std::size_t kLanes = 8;
using F64 = double __attribute__((vector_size(64)));
using I64 = std::int64_t __attribute__((vector_size(64)));
using U64 = std::uint64_t __attribute__((vector_size(64)));

#define FWUAV_SIMD_INLINE inline __attribute__((always_inline))

FWUAV_SIMD_INLINE F64 Splat(double x) { return F64{x, x, x, x, x, x, x, x}; }
FWUAV_SIMD_INLINE I64 SplatI(std::int64_t x) { return I64{x, x, x, x, x, x, x, x}; }

FWUAV_SIMD_INLINE F64 Load(const double* p) {
  F64 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
FWUAV_SIMD_INLINE void Store(double* p, F64 v) { std::memcpy(p, &v, sizeof v); }

// The first `lanes` (< kLanes) values from p, the others `pad`: a masked tail.
FWUAV_SIMD_INLINE F64 LoadPartial(const double* p, std::size_t lanes, double pad) {
  F64 v = Splat(pad);
  for (std::size_t l = 0; l < lanes; ++l) v[l] = p[l];
  return v;
}
FWUAV_SIMD_INLINE void StorePartial(double* p, F64 v, std::size_t lanes) {
  for (std::size_t l = 0; l < lanes; ++l) p[l] = v[l];
}

FWUAV_SIMD_INLINE U64 Bits(F64 x) { return reinterpret_cast<U64>(x); }
FWUAV_SIMD_INLINE F64 FromBits(U64 b) { return reinterpret_cast<F64>(b); }

// True if any lane of a comparison result is set. Only decides whether to skip work whose
// result would be discarded, so it never changes a value.
FWUAV_SIMD_INLINE bool Any(I64 mask) {
#if defined(__AVX512F__)
  const __m512i m = reinterpret_cast<__m512i>(mask);
  return _mm512_test_epi64_mask(m, m) != 0;
#else
  std::int64_t any = 0;
  for (std::size_t l = 0; l < kLanes; ++l) any |= mask[l];
  return any != 0;
#endif
}

// Correctly rounded per lane (IEEE-754 sqrt), so however it is compiled it gives one result.
FWUAV_SIMD_INLINE F64 Sqrt(F64 x) {
  for (std::size_t l = 0; l < kLanes; ++l) x[l] = std::sqrt(x[l]);
  return x;
}

// log2(x) for positive normal x.
// x = 2^k z with z in [sqrt(1/2), sqrt(2)) (exponent split as in musl's log), then
//   ln z = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...),  s = (z - 1)/(z + 1),  |s| <= 0.17158,
// summed to s^15: the remainder is <= 2 |s|^17 / 17 / (1 - s^2) = 1.2e-14 at the ends of the
// range and falls as |s|^17 inside; z - 1 is exact (Sterbenz), z + 1 and the division round
// once each, the Horner sum in w = s^2 <= 0.0294 adds < 2u. So |ln z - exact| <= 1.2e-14 * (|s|
// / 0.17158)^17 + 4u |ln z|, and log2 x = k + ln z log2(e) adds one rounding, u |log2 x|.
FWUAV_SIMD_INLINE F64 Log2(F64 x) {
  constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;
  constexpr std::uint64_t kExponentMask = 0xfff0000000000000ULL;
  const U64 ix = Bits(x);
  const U64 tmp = ix - kSqrtHalfBits;
  const I64 k = reinterpret_cast<I64>(tmp) >> 52;  // arithmetic shift: floor of the exponent
  const F64 z = FromBits(ix - (tmp & kExponentMask));
  const F64 s = (z - 1.0) / (z + 1.0);
  const F64 w = s * s;
  F64 p = Splat(2.0 / 15.0);
  p = p * w + 2.0 / 13.0;
  p = p * w + 2.0 / 11.0;
  p = p * w + 2.0 / 9.0;
  p = p * w + 2.0 / 7.0;
  p = p * w + 2.0 / 5.0;
  p = p * w + 2.0 / 3.0;
  p = p * w + 2.0;
  const F64 ln_z = s * p;
  return __builtin_convertvector(k, F64) + ln_z * 1.4426950408889634074;  // log2(e)
}

// 2^y, clamped to 2^-1022 .. 2^1023 (received powers and rates are far inside).
// y = n + f with n = round(y) (by adding 1.5 * 2^52), f = y - n exact, |f| <= 1/2; then
// 2^f = e^r, r = f ln 2 (one rounding, |r| <= 0.34658), by Taylor to r^12: the remainder is
// <= e^|r| |r|^13 / 13! = 2.4e-16; Horner in r adds < 3u; scaling by 2^n (built from n's bits)
// is exact. Relative error <= 2.4e-16 + 4u + |r|u(the rounding of r) < 1.0e-15.
FWUAV_SIMD_INLINE F64 Exp2(F64 y) {
  constexpr double kShifter = 0x1.8p52;
  y = y < -1022.0 ? Splat(-1022.0) : y;
  y = y > 1023.0 ? Splat(1023.0) : y;
  const F64 t = y + kShifter;
  const F64 n = t - kShifter;
  const F64 r = (y - n) * 0.69314718055994530942;  // ln 2
  F64 p = Splat(1.0 / 479001600.0);                // 1/12!
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // The low bits of t hold n; (n + 1023) << 52 is the bit pattern of 2^n.
  const F64 scale = FromBits((Bits(t) + 1023) << 52);
  return p * scale;
}

// atan(t) in radians, Cephes's atan (S. L. Moshier, Cephes Math Library): reduction to
// |x| <= 0.66 by atan t = pi/2 + atan(-1/t) (t > tan 3pi/8) or pi/4 + atan((t-1)/(t+1))
// (t > 0.66), then x + x^3 P(x^2)/Q(x^2) with Cephes's degree-4/5 coefficients. Odd: sign
// restored at the end.
FWUAV_SIMD_INLINE F64 Atan(F64 t) {
  constexpr double kTan3Pi8 = 2.41421356237309504880;
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
  const I64 negative = t < 0.0;
  const F64 a = negative ? -t : t;
  const I64 big = a > kTan3Pi8;
  const I64 mid = a > 0.66;  // (and not big)
  const F64 num = big ? Splat(-1.0) : (mid ? a - 1.0 : a);
  const F64 den = big ? a : (mid ? a + 1.0 : Splat(1.0));
  const F64 x = num / den;
  const F64 base = big ? Splat(1.57079632679489661923) : (mid ? Splat(0.78539816339744830962) : Splat(0.0));
  const F64 more = big ? Splat(kMoreBits) : (mid ? Splat(0.5 * kMoreBits) : Splat(0.0));
  const F64 z = x * x;
  F64 p = Splat(-8.750608600031904122785e-1);
  p = p * z + -1.615753718733365076637e1;
  p = p * z + -7.500855792314704667340e1;
  p = p * z + -1.228866684490136173410e2;
  p = p * z + -6.485021904942025371773e1;
  F64 q = z + 2.485846490142306297962e1;
  q = q * z + 1.650270098316988542046e2;
  q = q * z + 4.328810604912902668951e2;
  q = q * z + 4.853903996359136964868e2;
  q = q * z + 1.945506571482613964425e2;
  const F64 r = base + ((x * (z * p / q) + x) + more);
  return negative ? -r : r;
}

}  // namespace fwuav::simd

#pragma GCC diagnostic pop

#endif  // FWUAV_MODEL_SIMD_MATH_H_
