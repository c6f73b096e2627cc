// Philox4x32-10 over lanes of users and the draws of a block of users (DrawLinks,
// channel_draws.h): the integer half of the vector code, beside channel_draws_simd.h's
// floating-point half, on the packs of simd_pack.h (its MulWide is the pmuludq multiply, LowHigh
// the blend of Uniform53). Every operation is an exact integer operation, so the words are
// Random123's whatever the lane width, build type or instruction set (tested against
// r123::Philox4x32_R<10> on random counters and keys, channel_draws_simd_test.cc).
#ifndef FWUAV_MODEL_CHANNEL_DRAWS_PHILOX_H_
#define FWUAV_MODEL_CHANNEL_DRAWS_PHILOX_H_

#include <cstddef>
#include <cstdint>

#include "model/channel_draws_simd.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace fwuav::draws {

// Philox4x32-10 (Salmon et al., SC'11; Random123's philox4x32 with its constants and round
// order). A lane is one call: 64-bit lanes hold the 32-bit words in their low halves. Per round
// and lane, 2 pmuludq, 2 shifts and 4 xors: the products' high halves are left in place, since a
// multiply reads only the low 32 bits of its operand and a round's other words feed only a
// multiply or an xor, so only the final words are masked.
inline constexpr std::uint32_t kPhiloxM0 = 0xD2511F53, kPhiloxM1 = 0xCD9E8D57;
inline constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9, kPhiloxW1 = 0xBB67AE85;

// The round keys (Random123 bumps the key by (W0, W1) before each round after the first, mod
// 2^32), as vectors, so that the rounds xor them from memory.
template <typename UV>
struct RoundKeys {
  UV k0[10], k1[10];
};
template <typename UV>
FWUAV_SIMD_INLINE RoundKeys<UV> MakeRoundKeys(std::uint32_t key0, std::uint32_t key1) {
  RoundKeys<UV> r;
  for (std::uint32_t round = 0; round < 10; ++round) {
    r.k0[round] = UV{} + static_cast<std::uint32_t>(key0 + round * kPhiloxW0);
    r.k1[round] = UV{} + static_cast<std::uint32_t>(key1 + round * kPhiloxW1);
  }
  return r;
}

// Each register of a xor'ed with one round key.
template <typename UV, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<UV, K> XorKey(const simd::Pack<UV, K>& a, const UV& key) {
  simd::Pack<UV, K> r;
  for (std::size_t k = 0; k < K; ++k) r.v[k] = a.v[k] ^ key;
  return r;
}

// Rounds first..9 on K vectors of counters c[i] (word i; high halves ignored). Without masking.
template <bool kGeneric, std::size_t kFirst, typename UV, std::size_t K>
FWUAV_SIMD_INLINE void PhiloxRounds(simd::Pack<UV, K> (&c)[4], const RoundKeys<UV>& keys) {
  using P = simd::Pack<UV, K>;
  const P m0 = simd::Splat<UV, K>(kPhiloxM0), m1 = simd::Splat<UV, K>(kPhiloxM1);
#pragma GCC unroll 10
  for (std::size_t round = kFirst; round < 10; ++round) {
    const P p0 = simd::MulWide<kGeneric>(c[0], m0);
    const P p1 = simd::MulWide<kGeneric>(c[2], m1);
    c[0] = XorKey((p1 >> 32) ^ c[1], keys.k0[round]);
    c[2] = XorKey((p0 >> 32) ^ c[3], keys.k1[round]);
    c[1] = p1;  // lo1 (high half: hi1, ignored)
    c[3] = p0;  // lo0
  }
}

// Philox4x32-10 of arbitrary counters: c[i] = counter word i (low 32 bits) in, output word i
// out (high bits zero).
template <bool kGeneric = false, typename UV, std::size_t K>
FWUAV_SIMD_INLINE void Philox4x32x10(simd::Pack<UV, K> (&c)[4], std::uint32_t key0,
                                     std::uint32_t key1) {
  PhiloxRounds<kGeneric, 0>(c, MakeRoundKeys<UV>(key0, key1));
  for (auto& word : c) word = word & 0xffffffffULL;
}

// Philox4x32-10 of the counters (user, x, y, w) of one cell and purpose, for lanes of users: the
// words x, y, w are the same in every lane, so the first three rounds have lane-independent
// parts, computed once here (the same words, 70 instead of 80 lane operations per call):
//   round 0: word 0 = hi(M1 y) ^ x ^ k0[0] =: a and word 1 = lo(M1 y) are the same in every lane,
//            word 2 = hi(M0 user) ^ (w ^ k1[0]), word 3 = lo(M0 user);
//   round 1: M0 a is the same in every lane: word 0 = hi(M1 word2) ^ (lo(M1 y) ^ k0[1]),
//            word 2 = word3 ^ (hi(M0 a) ^ k1[1]), word 3 = lo(M0 a);
//   round 2: word 2 = hi(M0 word0) ^ (lo(M0 a) ^ k1[2]); the rest as any round.
struct CellWords {
  std::uint64_t w_k1;   // w ^ k1[0]
  std::uint64_t lo_k0;  // lo(M1 y) ^ k0[1]
  std::uint64_t hi_k1;  // hi(M0 a) ^ k1[1]
  std::uint64_t lo_k2;  // lo(M0 a) ^ k1[2]
};
FWUAV_SIMD_INLINE CellWords MakeCellWords(std::uint32_t key0, std::uint32_t key1, std::uint32_t x,
                                          std::uint32_t y, std::uint32_t w) {
  const std::uint64_t py = std::uint64_t{kPhiloxM1} * y;
  const std::uint32_t a = static_cast<std::uint32_t>(py >> 32) ^ x ^ key0;
  const std::uint64_t pa = std::uint64_t{kPhiloxM0} * a;
  const std::uint32_t k0_1 = key0 + kPhiloxW0, k1_1 = key1 + kPhiloxW1, k1_2 = key1 + 2 * kPhiloxW1;
  return {w ^ key1, static_cast<std::uint32_t>(py) ^ k0_1,
          static_cast<std::uint32_t>(pa >> 32) ^ k1_1, static_cast<std::uint32_t>(pa) ^ k1_2};
}
// Round 0's product M0 user, the one lane-dependent part of round 0 and the same for both
// purposes.
template <bool kGeneric = false, typename UV, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<UV, K> UserProducts(const simd::Pack<UV, K>& users) {
  return simd::MulWide<kGeneric>(users, simd::Splat<UV, K>(kPhiloxM0));
}
// The output words for the users of q0 = UserProducts(users) (low 32 bits; the high halves are
// NOT masked: callers read the low 32 bits only).
template <bool kGeneric = false, typename UV, std::size_t K>
FWUAV_SIMD_INLINE void CellPhiloxWords(const RoundKeys<UV>& keys, const CellWords& cw,
                                       const simd::Pack<UV, K>& q0, simd::Pack<UV, K> (&c)[4]) {
  using P = simd::Pack<UV, K>;
  const P m0 = simd::Splat<UV, K>(kPhiloxM0), m1 = simd::Splat<UV, K>(kPhiloxM1);
  const P q1 = simd::MulWide<kGeneric>((q0 >> 32) ^ cw.w_k1, m1);  // round 1 (round 0's word 2)
  c[0] = (q1 >> 32) ^ cw.lo_k0;
  c[1] = q1;
  c[2] = q0 ^ cw.hi_k1;
  const P p0 = simd::MulWide<kGeneric>(c[0], m0);  // round 2
  const P p1 = simd::MulWide<kGeneric>(c[2], m1);
  c[0] = XorKey((p1 >> 32) ^ c[1], keys.k0[2]);
  c[2] = (p0 >> 32) ^ cw.lo_k2;
  c[1] = p1;
  c[3] = p0;
  PhiloxRounds<kGeneric, 3>(c, keys);
}

// (hi * 2^32 + lo) >> 11 times 2^-53 per lane, from the low 32 bits of lo and hi: the scalar
// static_cast<double>(bits >> 11) * 0x1.0p-53, in [0, 1). Exact: hi * 2^-32 is the mantissa of
// 2^20 + hi * 2^-32 (ulp 2^-32) less 2^20, (lo >> 11) * 2^-53 that of 1/2 + (lo >> 11) * 2^-53
// less 1/2 (both subtractions exact), and their sum is a multiple of 2^-53 below 1. (lo >> 11
// is a 32-bit lane shift: the high half's bits it shifts in are replaced by the exponent.)
template <typename DV, typename UV, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<DV, K> Uniform53(const simd::Pack<UV, K>& lo,
                                              const simd::Pack<UV, K>& hi) {
  using P = simd::Pack<UV, K>;
  const P two20 = simd::Splat<UV, K>(0x4130000000000000ULL);
  const P half = simd::Splat<UV, K>(0x3fe0000000000000ULL);
  const simd::Pack<DV, K> a = simd::BitCast<DV>(simd::LowHigh(hi, two20)) - 0x1p20;
  const P lo11 = simd::BitCast<UV>(simd::BitCast<simd::U32WOf<UV>>(lo) >> 11);
  const simd::Pack<DV, K> b = simd::BitCast<DV>(simd::LowHigh(lo11, half)) - 0.5;
  return a + b;
}

// Users first_user + l for the lanes l of K vectors (uint32, wrapping).
template <typename UV, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<UV, K> Users(std::uint32_t first_user) {
  constexpr std::size_t kLanes = sizeof(UV) / 8;
  simd::Pack<UV, K> users;
  for (std::size_t k = 0; k < K; ++k) {
    UV lanes{};
    for (std::size_t l = 0; l < kLanes; ++l) lanes[l] = k * kLanes + l;
    users.v[k] = (lanes + first_user) & 0xffffffffULL;
  }
  return users;
}

// The lane-independent parts of one cell's draws (both purposes), for DrawBlock.
template <typename UV>
struct CellDraws {
  const RoundKeys<UV>& keys;
  CellWords los, shadowing;
};
template <typename UV>
FWUAV_SIMD_INLINE CellDraws<UV> MakeCellDraws(const RoundKeys<UV>& keys, std::uint32_t key0,
                                              std::uint32_t key1, std::uint32_t x, std::uint32_t y,
                                              std::uint32_t h8) {
  return {keys, MakeCellWords(key0, key1, x, y, h8 | 0u),  // purpose 0: the LoS uniform
          MakeCellWords(key0, key1, x, y, h8 | 1u)};       // purpose 1: the shadowing
}

// The draws of users first_user + l for the lanes l of K vectors: u_los[l] and, if kShadowing,
// normal[l], as channel_draws.h lays them out.
template <std::size_t K, bool kShadowing, bool kGeneric = false, typename UV>
FWUAV_SIMD_INLINE void DrawBlock(const CellDraws<UV>& cell, std::uint32_t first_user, double* u_los,
                                 double* normal) {
  using DV = simd::F64Of<UV>;
  const simd::Pack<UV, K> q0 = UserProducts<kGeneric>(Users<UV, K>(first_user));
  simd::Pack<UV, K> c[4];
  CellPhiloxWords<kGeneric>(cell.keys, cell.los, q0, c);
  simd::Store(u_los, Uniform53<DV>(c[0], c[1]));
  if constexpr (kShadowing) {
    CellPhiloxWords<kGeneric>(cell.keys, cell.shadowing, q0, c);
    const simd::Pack<DV, K> u1 = 1.0 - Uniform53<DV>(c[0], c[1]);  // exact, in (0, 1]
    const simd::Pack<DV, K> u2 = Uniform53<DV>(c[2], c[3]);
    simd::Store(normal, BoxMuller(u1, u2));
  }
}

}  // namespace fwuav::draws

#pragma GCC diagnostic pop

#endif  // FWUAV_MODEL_CHANNEL_DRAWS_PHILOX_H_
