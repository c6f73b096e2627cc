// The vector code behind DrawLinks (channel_draws.h, model.md §11), floating-point half:
// Box-Muller's logarithm and cosine in double precision with a fixed operation sequence, on the
// packs of simd_pack.h (the pack layer it shares with the channel kernel: Pack, its operators,
// BitCast, SelectBySign, Sqrt; channel_draws_philox.h has Philox and the uniforms). Ln is not
// simd_math.h's Log2: a longer series and a split ln 2 for a 6u relative bound.
//
// Why hand-written: speed and bit-exactness. The scalar loop it replaced (Random123 per link,
// then libm's log and cos) took ~125 cycles per 3GPP link of a 16-user DrawLinks call on Zen 3
// (BM_DrawLinks; in the sampled kernel Philox was 35 %, that loop 22 %, cos 18 % and log 6 % of
// 185 cycles per link); this code takes ~22 (Philox 2 x ~5, Box-Muller ~8, in a 16-user block),
// and BM_EnvStepModel/model:2/los:2/uavs:20 (UMa-AV, sampled) went from 183-235 to 62 cycles per
// link, model:1/los:2 (Al-Hourani, LoS draws only) from 62-64 to 30.
// libm's vector functions (libmvec) and compiler-chosen code would make the last bits depend on
// the build. Here every lane runs the same sequence of IEEE-754 operations and exact integer
// operations, written out in GCC vector extensions (no FMA is formed: the project compiles with
// -ffp-contract=off, no fast-math), so the results are the same bits whatever the lane width
// (16, 32 or 64 bytes), the build type (-O0, -O3, sanitizers) or the instruction set: the
// intrinsics (simd_pack.h's sqrt, blendv, pmuludq) are single exact operations with generic
// fallbacks, which the portable build uses where SSE2 has none.
//
// Error bounds (u = 2^-53; derivations at each function, checked against long double over 10^6
// points of the uniforms' grid in channel_draws_simd_test.cc, measured maxima in brackets):
//   Ln(x), x positive normal:  |Ln(x) / ln x - 1| < 6u = 6.7e-16 [2.7u]; exact 0 at x = 1
//   Cos2Pi(v), v in [0, 1):     |Cos2Pi(v) / cos(2 pi v) - 1| < 4u = 4.4e-16 [2.5u]; the
//                               reduction is exact, exact zeros at v = 1/4, 3/4
//   BoxMuller(u1, u2):          relative error <= 9u = 1.0e-15 [4.0u] against the exact
//                               sqrt(-2 ln u1) cos(2 pi u2) of the given u1, u2
// (Uniform53, channel_draws_philox.h, is exact.)
#ifndef FWUAV_MODEL_CHANNEL_DRAWS_SIMD_H_
#define FWUAV_MODEL_CHANNEL_DRAWS_SIMD_H_

#include <cstddef>
#include <cstdint>

#include "model/simd_pack.h"

// 32- and 64-byte vector arguments change the calling convention where AVX(-512) is not
// enabled; every function here is inlined, so no such call exists.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fwuav::draws {

// ln x for positive normal x (Box-Muller's x = u1 in [2^-53, 1]). x = 2^k z with z in
// [sqrt(1/2), sqrt 2) (musl's exponent split; k to double by the 2^52 shifter, exact), then
//   ln z = 2 atanh(s) = 2s + s w Q(w),  Q(w) = sum_{i=1..9} 2/(2i+1) w^(i-1),  w = s^2,
// s = (z - 1)/(z + 1), |s| <= 0.17158: the series' remainder is <= 2|s|^21 / 21 / (1 - s^2) =
// 8.3e-18 absolute, <= s^20 / 21 / (1 - s^2) = 2.4e-17 = 0.22u relative (50-digit check).
// Rounding: z - 1 is exact (Sterbenz), z + 1 and the division give s a relative error <= 2u; 2s
// is exact; s w Q is <= 1.01 % of ln z, and its relative error (s's 2u three times, Q's
// Estrin sum 3.5u, two products) <= 12.5u adds <= 0.13u; the final addition u:
// |ln_z / ln z - 1| <= 3.35u. Then ln x = k ln2_hi + (ln_z + k ln2_lo) with musl's 32-bit ln2_hi
// (k ln2_hi exact for |k| < 2^21; ln2_hi + ln2_lo = ln 2 within 1e-26): for k = 0 that is ln_z
// itself; otherwise |ln x| >= ln 2 - 0.3466 >= |ln z| and the two additions add <= 2u |ln x|:
// |Ln(x) / ln x - 1| <= 5.35u + 0.22u < 6u = 6.7e-16. Estrin's scheme (not Horner's) halves the
// dependency chain: the draws were latency-bound (a Horner Ln and Cos2Pi ran at ~2.4 operations
// per cycle of Zen 3's 4).
template <typename DV, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<DV, K> Ln(const simd::Pack<DV, K>& x) {
  using D = simd::Pack<DV, K>;
  using U = simd::Pack<simd::U64Of<DV>, K>;
  constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;
  constexpr std::uint64_t kExponentMask = 0xfff0000000000000ULL;
  constexpr std::uint64_t kShifterBits = 0x4330000000000000ULL;  // 2^52
  const U ix = simd::BitCast<simd::U64Of<DV>>(x);
  const U tmp = ix - kSqrtHalfBits;
  const D z = simd::BitCast<DV>(ix - (tmp & kExponentMask));
  // tmp + 1024 * 2^52 does not wrap for positive normal x: its top 12 bits are k + 1024.
  const U biased = (tmp + (std::uint64_t{1024} << 52)) >> 52;
  const D k = simd::BitCast<DV>(biased | kShifterBits) - (0x1p52 + 1024.0);
  const D s = (z - 1.0) / (z + 1.0);
  const D w = s * s;
  const D w2 = w * w;
  const D w4 = w2 * w2;
  // 2/(2i+1), i = 1..9, correctly rounded.
  const D e0 = w * 0x1.999999999999ap-2 + 0x1.5555555555555p-1;
  const D e1 = w * 0x1.c71c71c71c71cp-3 + 0x1.2492492492492p-2;
  const D e2 = w * 0x1.3b13b13b13b14p-3 + 0x1.745d1745d1746p-3;
  const D e3 = w * 0x1.e1e1e1e1e1e1ep-4 + 0x1.1111111111111p-3;
  const D f0 = e1 * w2 + e0;
  const D f1 = e3 * w2 + e2;
  const D q = (w4 * 0x1.af286bca1af28p-4 + f1) * w4 + f0;
  const D ln_z = (s + s) + (s * w) * q;
  constexpr double kLn2Hi = 0x1.62e42fee00000p-1, kLn2Lo = 0x1.a39ef35793c76p-33;
  return k * kLn2Hi + (ln_z + k * kLn2Lo);
}

// cos(2 pi v) for v in [0, 1) (any v in [0, 2^49) reduces exactly; Box-Muller's u2). r = 4v is
// exact; t = r + (1.5 * 2^52 + 1) rounds r to an integer q (t's low mantissa bits hold q + 1),
// and x = r - q is exact (Sterbenz), |x| <= 1/2, so cos(2 pi v) = cos((pi/2)(q + x)) is, by
// q mod 4, cos(pi x / 2), -sin, -cos, sin of it with no reduction error. On |pi x / 2| <= pi/4
//   sin(pi x / 2) = x (s0 + y R(y)),  R = s1 + s2 y + ... + s7 y^6,
//   cos(pi x / 2) = 1 + y T(y),        T = c1 + c2 y + ... + c8 y^7,  y = x^2,
// s_k = (-1)^k (pi/2)^(2k+1) / (2k+1)!, c_k = (-1)^k (pi/2)^(2k) / (2k)! correctly rounded
// (50-digit mpmath); the Taylor remainders alternate, <= (pi/4)^17 / 17! = 4.6e-17 (relative to
// sin <= 6.6e-17 = 0.59u) and (pi/4)^18 / 18! = 2.0e-18 (0.03u). Rounding: R and T by Estrin,
// dominated by s1 and c1 (the other terms <= 3 % and 5 %), err <= 3.5u each, y R and y T
// <= 5.5u. sin: y R <= 11.4 % of s0 + y R (>= 1.414) adds 0.63u, s0's rounding 0.56u, the
// addition and the product by x 2u: <= 3.2u + 0.59u; cos: |y T| <= 0.293 adds 1.61u absolute
// and the addition u, on a value >= 0.707: <= 3.3u. So |Cos2Pi(v) / cos(2 pi v) - 1| < 4u
// = 4.4e-16, with exact zeros at v = 1/4, 3/4.
template <typename DV, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<DV, K> Cos2Pi(const simd::Pack<DV, K>& v) {
  using D = simd::Pack<DV, K>;
  using U = simd::Pack<simd::U64Of<DV>, K>;
  constexpr double kShifter = 0x1.8p52 + 1.0;
  const D r = v * 4.0;
  const D t = r + kShifter;
  const D x = r - (t - kShifter);
  const D y = x * x;
  const D y2 = y * y;
  const D y4 = y2 * y2;
  const D se0 = y * 0x1.466bc6775aae2p-4 + -0x1.4abbce625be53p-1;
  const D se1 = y * 0x1.50783487ee782p-13 + -0x1.32d2cce62bd86p-8;
  const D se2 = y * 0x1.e8f434d018d63p-25 + -0x1.e3074fde8871fp-19;
  const D sf0 = se1 * y2 + se0;
  const D sf1 = y2 * -0x1.6fadb9f155744p-31 + se2;
  const D sin = (y * (sf1 * y4 + sf0) + 0x1.921fb54442d18p+0) * x;
  const D ce0 = y * 0x1.03c1f081b5ac4p-2 + -0x1.3bd3cc9be45dep+0;
  const D ce1 = y * 0x1.e1f506891babbp-11 + -0x1.55d3c7e3cbffap-6;
  const D ce2 = y * 0x1.f9d38a3763cc3p-22 + -0x1.a6d1f2a204a8cp-16;
  const D ce3 = y * 0x1.20c62c2f2d7f5p-34 + -0x1.b6e24f44b128fp-28;
  const D cf0 = ce1 * y2 + ce0;
  const D cf1 = ce3 * y2 + ce2;
  const D cos = y * (cf1 * y4 + cf0) + 1.0;
  // q + 1 in t's low bits: bit 0 set (q even) takes cos, bit 1 set (q mod 4 = 1, 2) negates.
  const U q1 = simd::BitCast<simd::U64Of<DV>>(t);
  const U sign = (q1 << 62) & 0x8000000000000000ULL;
  return simd::BitCast<DV>(simd::BitCast<simd::U64Of<DV>>(simd::SelectBySign(q1 << 63, cos, sin)) ^
                           sign);
}

// Box-Muller's standard normal sqrt(-2 ln u1) cos(2 pi u2), u1 in (0, 1], u2 in [0, 1): -2 Ln
// is exact scaling, the square root halves Ln's relative error (3u) and rounds once (u), and
// the product adds Cos2Pi's 4u and one rounding: relative error <= 9u = 1.0e-15.
template <typename DV, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<DV, K> BoxMuller(const simd::Pack<DV, K>& u1,
                                              const simd::Pack<DV, K>& u2) {
  return simd::Sqrt(Ln(u1) * -2.0) * Cos2Pi(u2);
}

}  // namespace fwuav::draws

#pragma GCC diagnostic pop

#endif  // FWUAV_MODEL_CHANNEL_DRAWS_SIMD_H_
