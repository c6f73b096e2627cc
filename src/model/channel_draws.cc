#include "model/channel_draws.h"

#include <Random123/philox.h>

#include <algorithm>
#include <cmath>
#include <numbers>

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

double UniformOf(std::uint32_t lo, std::uint32_t hi) {
  const std::uint64_t bits = (static_cast<std::uint64_t>(hi) << 32) | lo;
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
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
  const std::array<std::uint32_t, 2> key = {static_cast<std::uint32_t>(channel_seed),
                                            static_cast<std::uint32_t>(channel_seed >> 32)};
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t user = first_user + static_cast<std::uint32_t>(k);
    const std::array<std::uint32_t, 4> l =
        Philox4x32x10(DrawCounter(user, cell, DrawPurpose::kLos), key);
    u_los[k] = UniformOf(l[0], l[1]);
  }
  if (!shadowing) return;
  constexpr std::size_t kChunk = 64;
  double u1[kChunk], u2[kChunk];
  for (std::size_t k0 = 0; k0 < count; k0 += kChunk) {
    const std::size_t m = std::min(kChunk, count - k0);
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t user = first_user + static_cast<std::uint32_t>(k0 + k);
      const std::array<std::uint32_t, 4> s =
          Philox4x32x10(DrawCounter(user, cell, DrawPurpose::kShadowing), key);
      u1[k] = 1.0 - UniformOf(s[0], s[1]);
      u2[k] = UniformOf(s[2], s[3]);
    }
    for (std::size_t k = 0; k < m; ++k) {
      normal[k0 + k] = std::sqrt(-2.0 * std::log(u1[k])) * std::cos(2.0 * std::numbers::pi * u2[k]);
    }
  }
}

LinkDraws DrawLink(std::uint64_t channel_seed, std::uint32_t user, const ChannelCell& cell,
                   bool shadowing) {
  LinkDraws d;
  DrawLinks(channel_seed, user, 1, cell, shadowing, &d.u_los, &d.normal);
  return d;
}

}  // namespace fwuav
