#ifndef FWUAV_MODEL_CHANNEL_DRAWS_H_
#define FWUAV_MODEL_CHANNEL_DRAWS_H_

// The random channel draws of LosMode::kSampled (model.md §11): a pure function of a key through
// the counter-based generator Philox4x32-10 (Random123), so that every caller (environment,
// oracles, difference reward) sees the same realisation whatever the order or thread count.
//
// Key (2 x 32 bits) = the trial's channel_seed, low word first. Counter (4 x 32 bits):
//   word 0: the user's index j (uint32)
//   word 1: cell x = floor(uav_x / decorrelation_m), a signed 32-bit int (two's complement)
//   word 2: cell y = floor(uav_y / decorrelation_m), likewise
//   word 3: (cell h << 8) | purpose, cell h = floor(uav_h / 10 m) a signed 24-bit int
//           (kDecorrelationHeightM), purpose 0 = the LoS uniform, 1 = the shadowing's normal
// Cells are clamped to their ranges (a UAV 2e9 m away shares the last cell).

#include <array>
#include <cstddef>
#include <cstdint>

namespace fwuav {

// Height side of a draw's cell [m] (fixed; the horizontal side is ChannelParams::decorrelation_m).
inline constexpr double kDecorrelationHeightM = 10.0;

// Philox4x32-10 of Random123 (scalar): the 4 output words for counter `ctr` and key `key`. The
// draws use a vector implementation of it (channel_draws_philox.h), tested against this one.
std::array<std::uint32_t, 4> Philox4x32x10(const std::array<std::uint32_t, 4>& ctr,
                                           const std::array<std::uint32_t, 2>& key);

// The cell of a UAV's position (see above).
struct ChannelCell {
  std::int32_t x = 0, y = 0, h = 0;
};
ChannelCell CellOf(double uav_x_m, double uav_y_m, double uav_height_m, double decorrelation_m);

enum class DrawPurpose : std::uint32_t { kLos = 0, kShadowing = 1 };

// The counter of (user, cell, purpose).
std::array<std::uint32_t, 4> DrawCounter(std::uint32_t user, const ChannelCell& cell,
                                         DrawPurpose purpose);

// One link's draws: the uniform of its LoS decision (LoS iff u_los < P_LoS), in [0, 1) from
// words 1:0 of purpose kLos (top 53 bits, as Uniform01: ((w1 << 32 | w0) >> 11) * 2^-53), and a
// standard normal by Box-Muller, sqrt(-2 ln u1) cos(2 pi u2), u1 = 1 - uniform of words 1:0 and
// u2 = uniform of words 3:2 of purpose kShadowing (only when `shadowing`; else 0). Two Philox
// calls per link with shadowing, one without. Double precision throughout, by the fixed-sequence
// vector code of channel_draws_simd.h / channel_draws_philox.h (not libm): ln u1 within 6u and
// cos(2 pi u2) within 4u relative (its reduction is exact), the normal within 9u = 1.0e-15 of
// the exact value for these u1, u2 (u = 2^-53; measured 4.0u). Every code path calls this
// function or DrawLinks, whose lanes compute the same operations, so they agree exactly, and the
// bits are the same in every build type (golden hash in channel_draws_simd_test.cc).
struct LinkDraws {
  double u_los = 0.0;
  double normal = 0.0;
};
LinkDraws DrawLink(std::uint64_t channel_seed, std::uint32_t user, const ChannelCell& cell,
                   bool shadowing);

// DrawLink for users first_user .. first_user + count - 1 (uint32, wrapping) from one cell, into
// u_los[k] and normal[k] (normal untouched unless `shadowing`): the same doubles as DrawLink per
// user, whatever the count or the user's position, vectorised over users (16 per block with
// AVX2; the channel kernel's groups). ~22 cycles per link with shadowing, ~8 without, for a
// 16-user call on Zen 3 (BM_DrawLinks; the scalar Random123 + libm loop took ~125 and ~45).
void DrawLinks(std::uint64_t channel_seed, std::uint32_t first_user, std::size_t count,
               const ChannelCell& cell, bool shadowing, double* u_los, double* normal);

}  // namespace fwuav

#endif  // FWUAV_MODEL_CHANNEL_DRAWS_H_
