// The pack layer of the vector code: the channel kernel (channel_kernel.cc, through simd_math.h)
// and the keyed draws (channel_draws_simd.h, channel_draws_philox.h) use its types and operations.
//
// A Pack<T, K> is K GCC vector-extension registers of type T (16, 32 or 64 bytes); each
// operator applies one IEEE-754 operation (or one exact integer operation) to every lane, in an
// order fixed by the source and not by the optimiser. Compiled without -ffast-math and with
// -ffp-contract=off (no fused multiply-add), the results are bit-identical at -O0, -O3 and under
// the sanitizers; the intrinsics below (min, sqrt, blendv, pmuludq, a mask test) are single
// IEEE or exact integer operations with the same results as their generic fallbacks, which the
// portable build uses. K > 1 interleaves K independent dependency chains in program order.
//
// Every function is a template over the register type V as well as K: the kernels use F64N, this
// machine's native register (64 bytes with AVX-512, 32 with AVX, 16 otherwise), with as many
// registers as their lanes need, because GCC lowers operations on 64-byte vectors without
// AVX-512 through shuffles, the stack and scalar conversions (the paper's kernel ran 4x slower
// that way on AVX2). The lane width changes no per-lane operation, so it changes no result.
#ifndef FWUAV_MODEL_SIMD_PACK_H_
#define FWUAV_MODEL_SIMD_PACK_H_

#if defined(__SSE2__) || defined(__AVX__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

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

// Vectors of 64-bit lanes by size in bytes (16, 32 or 64; other sizes stay incomplete), and the
// 32-bit integers of the same lane count. (typedef, not using: GCC 12 drops a vector_size that
// depends on a template parameter from an alias declaration, leaving a scalar.)
template <std::size_t Bytes>
struct VectorTypes;
template <std::size_t Bytes>
requires(Bytes == 16 || Bytes == 32 || Bytes == 64) struct VectorTypes<Bytes> {
  typedef double F64 __attribute__((vector_size(Bytes)));
  typedef std::int64_t I64 __attribute__((vector_size(Bytes)));
  typedef std::uint64_t U64 __attribute__((vector_size(Bytes)));
  typedef std::int32_t I32 __attribute__((vector_size(Bytes / 2)));
  typedef float F32 __attribute__((vector_size(Bytes)));  // twice the lanes
  typedef std::int32_t I32W __attribute__((vector_size(Bytes)));
  typedef std::uint32_t U32W __attribute__((vector_size(Bytes)));
  typedef float F32H __attribute__((vector_size(Bytes / 2)));  // the same lanes
};
template <typename V>
using I64Of = typename VectorTypes<sizeof(V)>::I64;
template <typename V>
using U64Of = typename VectorTypes<sizeof(V)>::U64;
template <typename V>
using I32Of = typename VectorTypes<sizeof(V)>::I32;
// Floats (and 32-bit integers) filling a register of V's size, and floats of V's lane count.
template <typename V>
using F32Of = typename VectorTypes<sizeof(V)>::F32;
template <typename V>
using I32WOf = typename VectorTypes<sizeof(V)>::I32W;
template <typename V>
using U32WOf = typename VectorTypes<sizeof(V)>::U32W;
template <typename V>
using F32HOf = typename VectorTypes<sizeof(V)>::F32H;
template <typename V>
using F64Of = typename VectorTypes<sizeof(V)>::F64;

// This machine's native register of doubles.
#if defined(__AVX512F__)
inline constexpr std::size_t kNativeBytes = 64;
#elif defined(__AVX__)
inline constexpr std::size_t kNativeBytes = 32;
#else
inline constexpr std::size_t kNativeBytes = 16;
#endif
using F64N = VectorTypes<kNativeBytes>::F64;
using I64N = VectorTypes<kNativeBytes>::I64;
// The native register for 64-bit integer work (Philox in channel_draws_philox.h): 32-byte integer
// vectors need AVX2 (with AVX alone GCC splits them in two), so 16 bytes below it.
#if defined(__AVX512F__)
inline constexpr std::size_t kNativeIntBytes = 64;
#elif defined(__AVX2__)
inline constexpr std::size_t kNativeIntBytes = 32;
#else
inline constexpr std::size_t kNativeIntBytes = 16;
#endif

// K vectors: K * 8 lanes. Lanes are reached only through memory (Load/Store below), so that
// the registers of a Pack never need to live on the stack.
template <typename V, std::size_t K>
struct Pack {
  static constexpr std::size_t kLanes = K * (sizeof(V) / 8);  // (of 64-bit values)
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
FWUAV_SIMD_BINARY(^)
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

// Every lane x, as x - 0 on the vector type: GCC turns the scalar operand into a broadcast and
// folds the subtraction (x - (+0) is x for every x, -0 and NaN included). A loop over the lanes
// (as this was) GCC 12 sometimes compiled, in a kernel short of registers, into lane-by-lane
// inserts (vinsertps) at every use: 14 % more instructions in the Al-Hourani mean kernel's inner
// loop and ~25 % of its speed on Zen 3 (2026-12-24); an initialiser of all the lanes gave the
// broadcast too but cost the ASan build of channel_model_kernel.cc half as much time again.
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Splat(std::remove_cvref_t<decltype(V{}[0])> x) {
  const V lanes = x - V{};
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = lanes;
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

// a where the sign bit of mask's lane is set, else b (vblendvpd: a bit selection; the generic
// form spreads the sign bit over the lane and selects bits, the same result).
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> SelectBySign(const Pack<U64Of<V>, K>& mask, const Pack<V, K>& a,
                                          const Pack<V, K>& b) {
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) {
#if defined(__AVX__)
    if constexpr (sizeof(V) == 32) {
      r.v[k] = reinterpret_cast<V>(_mm256_blendv_pd(reinterpret_cast<__m256d>(b.v[k]),
                                                    reinterpret_cast<__m256d>(a.v[k]),
                                                    reinterpret_cast<__m256d>(mask.v[k])));
      continue;
    }
#endif
#if defined(__SSE4_1__)
    if constexpr (sizeof(V) == 16) {
      r.v[k] = reinterpret_cast<V>(_mm_blendv_pd(reinterpret_cast<__m128d>(b.v[k]),
                                                 reinterpret_cast<__m128d>(a.v[k]),
                                                 reinterpret_cast<__m128d>(mask.v[k])));
      continue;
    }
#endif
    using U = U64Of<V>;
    const U m = U{} - (mask.v[k] >> 63);  // all ones where the sign bit is set
    r.v[k] =
        reinterpret_cast<V>((reinterpret_cast<U>(a.v[k]) & m) | (reinterpret_cast<U>(b.v[k]) & ~m));
  }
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

// min(a, b) = a < b ? a : b per lane.
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Min(const Pack<V, K>& a, const Pack<V, K>& b) {
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = a.v[k] < b.v[k] ? a.v[k] : b.v[k];
  return r;
}
// max(a, b) = a > b ? a : b per lane.
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Max(const Pack<V, K>& a, const Pack<V, K>& b) {
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = a.v[k] > b.v[k] ? a.v[k] : b.v[k];
  return r;
}

// True if a < b in any lane. Only decides whether to skip work whose result would be
// discarded, so it never changes a value.
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE bool AnyLess(const Pack<V, K>& a, double b) {
#if defined(__AVX512F__)
  if constexpr (sizeof(V) == 64) {
    unsigned any = 0;
    const __m512d bv = _mm512_set1_pd(b);
    for (std::size_t k = 0; k < K; ++k) {
      any |= _mm512_cmp_pd_mask(reinterpret_cast<__m512d>(a.v[k]), bv, _CMP_LT_OQ);
    }
    return any != 0;
  }
#endif
#if defined(__AVX__)
  if constexpr (sizeof(V) == 32) {
    int any = 0;
    const __m256d bv = _mm256_set1_pd(b);
    for (std::size_t k = 0; k < K; ++k) {
      any |= _mm256_movemask_pd(_mm256_cmp_pd(reinterpret_cast<__m256d>(a.v[k]), bv, _CMP_LT_OQ));
    }
    return any != 0;
  }
#endif
  I64Of<V> any = a.v[0] < b;
  for (std::size_t k = 1; k < K; ++k) any |= a.v[k] < b;
  for (std::size_t l = 1; l < sizeof(V) / 8; ++l) any[0] |= any[l];
  return any[0] != 0;
}

template <typename V, std::size_t K, typename E>
FWUAV_SIMD_INLINE Pack<V, K> Load(const E* p) {
  constexpr std::size_t kPer = sizeof(V) / sizeof(E);
  static_assert(sizeof(E) * kPer == sizeof(V));
  Pack<V, K> r;
  for (std::size_t k = 0; k < K; ++k) std::memcpy(&r.v[k], p + k * kPer, sizeof(V));
  return r;
}
template <typename V, std::size_t K, typename E>
FWUAV_SIMD_INLINE void Store(E* p, const Pack<V, K>& a) {
  constexpr std::size_t kPer = sizeof(V) / sizeof(E);
  static_assert(sizeof(E) * kPer == sizeof(V));
  for (std::size_t k = 0; k < K; ++k) std::memcpy(p + k * kPer, &a.v[k], sizeof(V));
}
// The first `lanes` values from p, the others `pad`: a masked tail.
template <std::size_t K, typename V = F64>
FWUAV_SIMD_INLINE Pack<V, K> LoadPartial(const double* p, std::size_t lanes, double pad) {
  constexpr std::size_t kCount = K * (sizeof(V) / sizeof(double));
  double buffer[kCount];
  for (std::size_t l = 0; l < kCount; ++l) buffer[l] = l < lanes ? p[l] : pad;
  return Load<V, K>(buffer);
}
template <typename V, std::size_t K, typename E>
FWUAV_SIMD_INLINE void StorePartial(E* p, const Pack<V, K>& a, std::size_t lanes) {
  E buffer[K * (sizeof(V) / sizeof(E))];
  Store(buffer, a);
  for (std::size_t l = 0; l < lanes; ++l) p[l] = buffer[l];
}

// Correctly rounded per lane (IEEE-754 sqrt), so however it is compiled it gives one result;
// lanes of doubles or of floats.
template <typename V, std::size_t K>
FWUAV_SIMD_INLINE Pack<V, K> Sqrt(const Pack<V, K>& x) {
  using E = std::remove_cvref_t<decltype(V{}[0])>;
  [[maybe_unused]] constexpr bool kFloat = std::is_same_v<E, float>;
  Pack<V, K> r;
#if defined(__AVX512F__)
  if constexpr (sizeof(V) == 64) {
    for (std::size_t k = 0; k < K; ++k) {
      if constexpr (kFloat) {
        r.v[k] =
            reinterpret_cast<V>(_mm512_maskz_sqrt_ps(0xffff, reinterpret_cast<__m512>(x.v[k])));
      } else {
        r.v[k] = reinterpret_cast<V>(_mm512_maskz_sqrt_pd(0xff, reinterpret_cast<__m512d>(x.v[k])));
      }
    }
    return r;
  }
#endif
#if defined(__AVX__)
  if constexpr (sizeof(V) == 32) {
    for (std::size_t k = 0; k < K; ++k) {
      if constexpr (kFloat) {
        r.v[k] = reinterpret_cast<V>(_mm256_sqrt_ps(reinterpret_cast<__m256>(x.v[k])));
      } else {
        r.v[k] = reinterpret_cast<V>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x.v[k])));
      }
    }
    return r;
  }
#endif
#if defined(__SSE2__)
  if constexpr (sizeof(V) == 16) {
    for (std::size_t k = 0; k < K; ++k) {
      if constexpr (kFloat) {
        r.v[k] = reinterpret_cast<V>(_mm_sqrt_ps(reinterpret_cast<__m128>(x.v[k])));
      } else {
        r.v[k] = reinterpret_cast<V>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x.v[k])));
      }
    }
    return r;
  }
#endif
  for (std::size_t k = 0; k < K; ++k) {
    for (std::size_t l = 0; l < sizeof(V) / sizeof(E); ++l) r.v[k][l] = __builtin_sqrt(x.v[k][l]);
  }
  return r;
}

// The full 64-bit product of the low 32 bits of each 64-bit unsigned lane (pmuludq; the high
// halves of a and b are ignored). GCC 12 does not form pmuludq from the masked product, which
// then costs three multiplies; the intrinsics are the same exact integer operation. kGeneric
// forces the masked product (tests).
template <bool kGeneric = false, typename U, std::size_t K>
FWUAV_SIMD_INLINE Pack<U, K> MulWide(const Pack<U, K>& a, const Pack<U, K>& b) {
  static_assert(std::is_same_v<U, U64Of<U>>);
  Pack<U, K> r;
  for (std::size_t k = 0; k < K; ++k) {
    if constexpr (!kGeneric) {
#if defined(__AVX512F__)
      if constexpr (sizeof(U) == 64) {
        // (The zero-masked form with a full mask: GCC 12 warns about the plain one's undefined
        // source.)
        r.v[k] = reinterpret_cast<U>(_mm512_maskz_mul_epu32(0xff, reinterpret_cast<__m512i>(a.v[k]),
                                                            reinterpret_cast<__m512i>(b.v[k])));
        continue;
      }
#endif
#if defined(__AVX2__)
      if constexpr (sizeof(U) == 32) {
        r.v[k] = reinterpret_cast<U>(
            _mm256_mul_epu32(reinterpret_cast<__m256i>(a.v[k]), reinterpret_cast<__m256i>(b.v[k])));
        continue;
      }
#endif
#if defined(__SSE2__)
      if constexpr (sizeof(U) == 16) {
        r.v[k] = reinterpret_cast<U>(
            _mm_mul_epu32(reinterpret_cast<__m128i>(a.v[k]), reinterpret_cast<__m128i>(b.v[k])));
        continue;
      }
#endif
    }
    r.v[k] = (a.v[k] & 0xffffffffULL) * (b.v[k] & 0xffffffffULL);
  }
  return r;
}

// Per 64-bit lane: the low 32 bits of a, the high 32 bits of b (one vpblendd).
template <typename U, std::size_t K>
FWUAV_SIMD_INLINE Pack<U, K> LowHigh(const Pack<U, K>& a, const Pack<U, K>& b) {
  using W = U32WOf<U>;
  Pack<U, K> r;
  for (std::size_t k = 0; k < K; ++k) {
    const W wa = reinterpret_cast<W>(a.v[k]), wb = reinterpret_cast<W>(b.v[k]);
    if constexpr (sizeof(U) == 16) {
      r.v[k] = reinterpret_cast<U>(__builtin_shufflevector(wa, wb, 0, 5, 2, 7));
    } else if constexpr (sizeof(U) == 32) {
      r.v[k] = reinterpret_cast<U>(__builtin_shufflevector(wa, wb, 0, 9, 2, 11, 4, 13, 6, 15));
    } else {
      r.v[k] = reinterpret_cast<U>(__builtin_shufflevector(wa, wb, 0, 17, 2, 19, 4, 21, 6, 23, 8,
                                                           25, 10, 27, 12, 29, 14, 31));
    }
  }
  return r;
}

}  // namespace fwuav::simd

#pragma GCC diagnostic pop

#endif  // FWUAV_MODEL_SIMD_PACK_H_
