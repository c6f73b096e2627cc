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

// Philox4x32-10 of Random123: the 4 output words for counter `ctr` and key `key`.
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
// words 1:0 of purpose kLos (top 53 bits, as Uniform01), and a standard normal by Box-Muller,
// sqrt(-2 ln u1) cos(2 pi u2), u1 = 1 - uniform of words 1:0 and u2 = uniform of words 3:2 of
// purpose kShadowing (only when `shadowing`; else 0). Double precision, libm; every code path
// calls this function, so they agree exactly.
struct LinkDraws {
  double u_los = 0.0;
  double normal = 0.0;
};
LinkDraws DrawLink(std::uint64_t channel_seed, std::uint32_t user, const ChannelCell& cell,
                   bool shadowing);

// DrawLink for users first_user .. first_user + count - 1 from one cell, into u_los[k] and
// normal[k] (normal untouched unless `shadowing`): the same doubles as DrawLink per user, in
// loops the processor can overlap (the channel kernel's lanes).
void DrawLinks(std::uint64_t channel_seed, std::uint32_t first_user, std::size_t count,
               const ChannelCell& cell, bool shadowing, double* u_los, double* normal);

}  // namespace fwuav

#endif  // FWUAV_MODEL_CHANNEL_DRAWS_H_
