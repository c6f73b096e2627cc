// The vector code behind DrawLinks (channel_draws.h, model.md §11), floating-point half:
// Box-Muller's logarithm and cosine in double precision with a fixed operation sequence, on
// packs of GCC vector-extension registers (channel_draws_philox.h has Philox and the uniforms).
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
// intrinsics (sqrt, blendv, pmuludq) are single exact operations with generic fallbacks, which
// the portable build uses where SSE2 has none.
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

#if defined(__SSE2__) || defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

// 32- and 64-byte vector arguments change the calling convention where AVX(-512) is not
// enabled; every function here is inlined, so no such call exists.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fwuav::draws {

#define FWUAV_DRAWS_INLINE inline __attribute__((always_inline))

// Vectors of 64-bit lanes by size in bytes.
template <std::size_t Bytes>
struct Vec;
template <>
struct Vec<16> {
  using U = std::uint64_t __attribute__((vector_size(16)));
  using D = double __attribute__((vector_size(16)));
  using W = std::uint32_t __attribute__((vector_size(16)));  // 32-bit lanes
};
template <>
struct Vec<32> {
  using U = std::uint64_t __attribute__((vector_size(32)));
  using D = double __attribute__((vector_size(32)));
  using W = std::uint32_t __attribute__((vector_size(32)));  // 32-bit lanes
};
template <>
struct Vec<64> {
  using U = std::uint64_t __attribute__((vector_size(64)));
  using D = double __attribute__((vector_size(64)));
  using W = std::uint32_t __attribute__((vector_size(64)));  // 32-bit lanes
};

// The native width for integer work: 64 bytes with AVX-512, 32 with AVX2, else 16 (SSE2 or the
// generic lowering). It changes no per-lane operation, so it changes no result.
#if defined(__AVX512F__)
inline constexpr std::size_t kNativeBytes = 64;
#elif defined(__AVX2__)
inline constexpr std::size_t kNativeBytes = 32;
#else
inline constexpr std::size_t kNativeBytes = 16;
#endif

template <typename DV>
using UOf = typename Vec<sizeof(DV)>::U;
template <typename UV>
using WOf = typename Vec<sizeof(UV)>::W;
template <typename V>
using ElementOf = std::remove_cvref_t<decltype(V{}[0])>;

// K vectors of one type: each operator applies one operation to every lane of every vector, the
// K vectors in turn, so that program order interleaves K independent dependency chains.
template <typename V, std::size_t K>
struct Pack {
  V v[K];
};

template <typename S>
concept Scalar = std::is_arithmetic_v<S>;

#define FWUAV_DRAWS_BINARY(op)                                                           \
  template <typename V, std::size_t K>                                                   \
  FWUAV_DRAWS_INLINE Pack<V, K> operator op(const Pack<V, K>& a, const Pack<V, K>& b) {  \
    Pack<V, K> r;                                                                        \
    for (std::size_t k = 0; k < K; ++k) r.v[k] = a.v[k] op b.v[k];                       \
    return r;                                                                            \
  }                                                                                      \
  template <typename V, std::size_t K, Scalar S>                                         \
  FWUAV_DRAWS_INLINE Pack<V, K> operator op(const Pack<V, K>& a, S b) {                  \
    Pack<V, K> r;                                                                        \
    for (std::size_t k = 0; k < K; ++k) r.v[k] = a.v[k] op static_cast<ElementOf<V>>(b); \
    return r;                                                                            \
  }                                                                                      \
  template <typename V, std::size_t K, Scalar S>                                         \
  FWUAV_DRAWS_INLINE Pack<V, K> operator op(S a, const Pack<V, K>& b) {                  \
    Pack<V, K> r;                                                                        \
    for (std::size_t k = 0; k < K; ++k) r.v[k] = static_cast<ElementOf<V>>(a) op b.v[k]; \
    return r;                                                                            \
  }
FWUAV_DRAWS_BINARY(+)
FWUAV_DRAWS_BINARY(-)
FWUAV_DRAWS_BINARY(*)
FWUAV_DRAWS_BINARY(/)
FWUAV_DRAWS_BINARY(&)
FWUAV_DRAWS_BINARY(|)
FWUAV_DRAWS_BINARY(^)
FWUAV_DRAWS_BINARY(<<)
FWUAV_DRAWS_BINARY(>>)
#undef FWUAV_DRAWS_BINARY

// Bit reinterpretation.
template <typename To, typename V, std::size_t K>
FWUAV_DRAWS_INLINE Pack<To, K> As(const Pack<V, K>& a) {
  static_assert(sizeof(To) == sizeof(V));
  Pack<To, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = reinterpret_cast<To>(a.v[k]);
  return r;
}
template <typename V, std::size_t K, typename E>
FWUAV_DRAWS_INLINE void Store(E* p, const Pack<V, K>& a) {
  static_assert(sizeof(V) % sizeof(E) == 0);
  for (std::size_t k = 0; k < K; ++k)
    std::memcpy(p + k * (sizeof(V) / sizeof(E)), &a.v[k], sizeof(V));
}

// a where the sign bit of mask's lane is set, else b (vblendvpd: a bit selection).
template <typename DV, std::size_t K>
FWUAV_DRAWS_INLINE Pack<DV, K> SelectBySign(const Pack<UOf<DV>, K>& mask, const Pack<DV, K>& a,
                                            const Pack<DV, K>& b) {
  Pack<DV, K> r;
  for (std::size_t k = 0; k < K; ++k) {
#if defined(__AVX__)
    if constexpr (sizeof(DV) == 32) {
      r.v[k] = reinterpret_cast<DV>(_mm256_blendv_pd(reinterpret_cast<__m256d>(b.v[k]),
                                                     reinterpret_cast<__m256d>(a.v[k]),
                                                     reinterpret_cast<__m256d>(mask.v[k])));
      continue;
    }
#endif
#if defined(__SSE4_1__)
    if constexpr (sizeof(DV) == 16) {
      r.v[k] = reinterpret_cast<DV>(_mm_blendv_pd(reinterpret_cast<__m128d>(b.v[k]),
                                                  reinterpret_cast<__m128d>(a.v[k]),
                                                  reinterpret_cast<__m128d>(mask.v[k])));
      continue;
    }
#endif
    using UV = UOf<DV>;
    const UV m = UV{} - (mask.v[k] >> 63);  // all ones where the sign bit is set
    r.v[k] = reinterpret_cast<DV>((reinterpret_cast<UV>(a.v[k]) & m) |
                                  (reinterpret_cast<UV>(b.v[k]) & ~m));
  }
  return r;
}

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
FWUAV_DRAWS_INLINE Pack<DV, K> Ln(const Pack<DV, K>& x) {
  using D = Pack<DV, K>;
  using U = Pack<UOf<DV>, K>;
  constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;
  constexpr std::uint64_t kExponentMask = 0xfff0000000000000ULL;
  constexpr std::uint64_t kShifterBits = 0x4330000000000000ULL;  // 2^52
  const U ix = As<UOf<DV>>(x);
  const U tmp = ix - kSqrtHalfBits;
  const D z = As<DV>(ix - (tmp & kExponentMask));
  // tmp + 1024 * 2^52 does not wrap for positive normal x: its top 12 bits are k + 1024.
  const U biased = (tmp + (std::uint64_t{1024} << 52)) >> 52;
  const D k = As<DV>(biased | kShifterBits) - (0x1p52 + 1024.0);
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
FWUAV_DRAWS_INLINE Pack<DV, K> Cos2Pi(const Pack<DV, K>& v) {
  using D = Pack<DV, K>;
  using U = Pack<UOf<DV>, K>;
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
  const U q1 = As<UOf<DV>>(t);
  const U sign = (q1 << 62) & 0x8000000000000000ULL;
  return As<DV>(As<UOf<DV>>(SelectBySign(q1 << 63, cos, sin)) ^ sign);
}

// Correctly rounded square root per lane (one IEEE operation however it is compiled).
template <typename DV, std::size_t K>
FWUAV_DRAWS_INLINE Pack<DV, K> Sqrt(Pack<DV, K> x) {
  for (DV& d : x.v) {
#if defined(__AVX512F__)
    if constexpr (sizeof(DV) == 64) {
      d = reinterpret_cast<DV>(_mm512_maskz_sqrt_pd(0xff, reinterpret_cast<__m512d>(d)));
      continue;
    }
#endif
#if defined(__AVX__)
    if constexpr (sizeof(DV) == 32) {
      d = reinterpret_cast<DV>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(d)));
      continue;
    }
#endif
#if defined(__SSE2__)
    if constexpr (sizeof(DV) == 16) {
      d = reinterpret_cast<DV>(_mm_sqrt_pd(reinterpret_cast<__m128d>(d)));
      continue;
    }
#endif
    for (std::size_t l = 0; l < sizeof(DV) / 8; ++l) d[l] = __builtin_sqrt(d[l]);
  }
  return x;
}

// Box-Muller's standard normal sqrt(-2 ln u1) cos(2 pi u2), u1 in (0, 1], u2 in [0, 1): -2 Ln
// is exact scaling, the square root halves Ln's relative error (3u) and rounds once (u), and
// the product adds Cos2Pi's 4u and one rounding: relative error <= 9u = 1.0e-15.
template <typename DV, std::size_t K>
FWUAV_DRAWS_INLINE Pack<DV, K> BoxMuller(const Pack<DV, K>& u1, const Pack<DV, K>& u2) {
  return Sqrt(Ln(u1) * -2.0) * Cos2Pi(u2);
}

}  // namespace fwuav::draws

#pragma GCC diagnostic pop

#endif  // FWUAV_MODEL_CHANNEL_DRAWS_SIMD_H_
