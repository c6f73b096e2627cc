#include "model/channel_draws.h"

#include <Random123/philox.h>

#include <algorithm>
#include <cmath>

#include "model/channel_draws_philox.h"

namespace fwuav {

std::array<std::uint32_t, 4> Philox4x32x10(const std::array<std::uint32_t, 4>& ctr,
                                           const std::array<std::uint32_t, 2>& key) {
  r123::Philox4x32_R<10> philox;
  const r123::Philox4x32_R<10>::ctr_type c = {{ctr[0], ctr[1], ctr[2], ctr[3]}};
  const r123::Philox4x32_R<10>::key_type k = {{key[0], key[1]}};
  const r123::Philox4x32_R<10>::ctr_type r = philox(c, k);
  return {r[0], r[1], r[2], r[3]};
}

namespace {

// floor(v) clamped to [lo, hi] (NaN to lo), as an integer.
std::int32_t ClampedFloor(double v, double lo, double hi) {
  const double f = std::floor(v);
  if (!(f >= lo)) return static_cast<std::int32_t>(lo);
  return static_cast<std::int32_t>(std::min(f, hi));
}

// DrawLinks with the shadowing fixed: blocks of kBlock vectors, then the tail one vector at a
// time (its unused lanes are computed for users beyond the count and dropped; each lane's value
// depends on its own user only, so a user's doubles are the same in any block or position).
template <bool kShadowing>
void DrawLinksOf(std::uint32_t key0, std::uint32_t key1, std::uint32_t first_user,
                 std::size_t count, const ChannelCell& cell, double* u_los, double* normal) {
  using UV = simd::VectorTypes<simd::kNativeIntBytes>::U64;
  constexpr std::size_t kLanes = sizeof(UV) / 8;
  // 4 vectors per block (16 users with AVX2, the kernel's group): BM_DrawLinks with shadowing
  // took 21.5 cycles per link with 4, 29.5 with 2 and 30.7 with 1 (Zen 3; the longer block
  // interleaves more independent chains and shares the broadcast constants).
  constexpr std::size_t kBlock = 4;
  // The round keys of the last seed, per thread (a trial's draws share one seed; the 20 key
  // vectors cost ~4 cycles per link of a 16-user call when made per call).
  thread_local struct {
    bool valid;
    std::uint64_t seed;
    draws::RoundKeys<UV> keys;
  } cache;
  const std::uint64_t seed = (std::uint64_t{key1} << 32) | key0;
  if (!cache.valid || cache.seed != seed) {
    cache.keys = draws::MakeRoundKeys<UV>(key0, key1);
    cache.seed = seed;
    cache.valid = true;
  }
  const draws::CellDraws<UV> c = draws::MakeCellDraws<UV>(
      cache.keys, key0, key1, static_cast<std::uint32_t>(cell.x),
      static_cast<std::uint32_t>(cell.y), static_cast<std::uint32_t>(cell.h) << 8);
  std::size_t k = 0;
  for (; k + kBlock * kLanes <= count; k += kBlock * kLanes) {
    draws::DrawBlock<kBlock, kShadowing>(c, first_user + static_cast<std::uint32_t>(k), u_los + k,
                                         normal + k);
  }
  for (; k < count; k += kLanes) {
    double u[kLanes], z[kLanes];
    draws::DrawBlock<1, kShadowing>(c, first_user + static_cast<std::uint32_t>(k), u, z);
    const std::size_t m = std::min(kLanes, count - k);
    std::copy(u, u + m, u_los + k);
    if constexpr (kShadowing) std::copy(z, z + m, normal + k);
  }
}

}  // namespace

ChannelCell CellOf(double uav_x_m, double uav_y_m, double uav_height_m, double decorrelation_m) {
  constexpr double kLo32 = -2147483648.0, kHi32 = 2147483647.0;
  constexpr double kLo24 = -8388608.0, kHi24 = 8388607.0;
  return {ClampedFloor(uav_x_m / decorrelation_m, kLo32, kHi32),
          ClampedFloor(uav_y_m / decorrelation_m, kLo32, kHi32),
          ClampedFloor(uav_height_m / kDecorrelationHeightM, kLo24, kHi24)};
}

std::array<std::uint32_t, 4> DrawCounter(std::uint32_t user, const ChannelCell& cell,
                                         DrawPurpose purpose) {
  return {user, static_cast<std::uint32_t>(cell.x), static_cast<std::uint32_t>(cell.y),
          (static_cast<std::uint32_t>(cell.h) << 8) | static_cast<std::uint32_t>(purpose)};
}

void DrawLinks(std::uint64_t channel_seed, std::uint32_t first_user, std::size_t count,
               const ChannelCell& cell, bool shadowing, double* u_los, double* normal) {
  const auto key0 = static_cast<std::uint32_t>(channel_seed);
  const auto key1 = static_cast<std::uint32_t>(channel_seed >> 32);
  if (shadowing) {
    DrawLinksOf<true>(key0, key1, first_user, count, cell, u_los, normal);
  } else {
    DrawLinksOf<false>(key0, key1, first_user, count, cell, u_los, normal);
  }
}

LinkDraws DrawLink(std::uint64_t channel_seed, std::uint32_t user, const ChannelCell& cell,
                   bool shadowing) {
  LinkDraws d;
  DrawLinks(channel_seed, user, 1, cell, shadowing, &d.u_los, &d.normal);
  return d;
}

}  // namespace fwuav
