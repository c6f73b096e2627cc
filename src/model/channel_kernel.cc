// The channel step, SPEC §3, on eight users at a time with the fixed-sequence vector math of
// simd_math.h.
//
// Per link i -> j, with d^2 = dx^2 + dy^2 and r^2 = d^2 + h^2:
//   S = p c * 10^(mu_dB/10) * (r^2)^(-alpha/2) = 2^(log2(p c) + mu_dB log2(10)/10
//                                                  - alpha/2 log2(r^2))
// so one Log2 and one Exp2 per link. The antenna gain mu_dB = -min(floor, slope (theta/eta)^2)
// is at its floor for theta >= theta* = eta sqrt(floor/slope) (38.7 deg with the defaults),
// i.e. for d^2 >= tan^2(theta*) h^2 (d > 0.80 h): there mu_dB is a constant and no angle is
// needed. Only a group of eight links with a user inside the cone computes the angle (Atan),
// and keeps it on those lanes; with the paper's densities that is a few groups per UAV.
//
// Why hand-written: the loop used to be compiled with -ffast-math so that GCC called glibc's
// libmvec (atan, exp, log), which made -O0 builds (scalar libm) differ from -O3 builds in the
// last bits. Here every operation is spelt out on explicit lanes (no auto-vectorisation, no
// fast-math, -ffp-contract=off, see CMakeLists.txt), so Debug, Release and sanitizer builds give
// the same bits (golden test in channel_kernel_test.cc). Received powers agree with the scalar
// reference ReceivedPowerW (libm pow) to <= 1.7e-14 relative (simd_math.h), rates to the same
// order; measured speed in README.md "Performance".
//
// Users are taken eight at a time in the outer loop and UAVs in the inner loop, so that the
// users' best/total/serving stay in registers across all UAVs and the user coordinates are read
// once per step; a tail of fewer than eight users runs on padded lanes that are never stored.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "model/antenna.h"
#include "model/channel.h"
#include "model/simd_math.h"

namespace fwuav {

namespace {

using simd::F64;
using simd::I64;
using simd::kLanes;

// Padding coordinate of the lanes of a tail: far from every UAV (out of every cone) and finite.
constexpr double kPadM = 1e6;

// The per-link constants of the formula above.
struct LinkConstants {
  explicit LinkConstants(const ChannelParams& params)
      : log2_pc(std::log2(params.tx_power_w * LinearFromDb(params.near_field_loss_db))),
        log2_per_db(std::numbers::ln10 / 10.0 / std::numbers::ln2),
        log2_pc_floor(log2_pc - params.gain_floor_db * log2_per_db),
        rad_to_scaled((180.0 / std::numbers::pi) / params.beamwidth_deg),
        slope_db(params.gain_slope_db),
        floor_db(params.gain_floor_db),
        neg_half_alpha(-params.pathloss_exponent / 2.0),
        cone_tan2(ConeTan2(params)) {}

  // In the cone (angle needed) iff d^2 < cone_tan2 h^2: tan^2(theta*) with a margin of 1e-9
  // towards the cone (a lane just outside computes its angle and is still floored by the min);
  // +inf where the floor is never reached, -1 where it always is.
  static double ConeTan2(const ChannelParams& p) {
    if (p.gain_floor_db <= 0.0) return -1.0;  // slope x^2 >= 0 >= floor: always the floor
    if (p.gain_slope_db <= 0.0) return std::numeric_limits<double>::infinity();
    const double theta_star_deg = p.beamwidth_deg * std::sqrt(p.gain_floor_db / p.gain_slope_db);
    if (!(theta_star_deg < 90.0)) return std::numeric_limits<double>::infinity();
    const double t = std::tan(theta_star_deg * (std::numbers::pi / 180.0));
    return t * t * (1.0 + 1e-9);
  }

  // S for squared horizontal distance d2 from a UAV at height h (h2 = h^2, cone_d2 =
  // cone_tan2 h^2).
  F64 ReceivedW(F64 d2, double h, double h2, double cone_d2) const {
    const F64 log2_r2 = simd::Log2(d2 + h2);
    F64 c = simd::Splat(log2_pc_floor);
    const I64 cone = d2 < cone_d2;
    if (simd::Any(cone)) {
      const F64 x = simd::Atan(simd::Sqrt(d2) / h) * rad_to_scaled;
      const F64 attenuation = slope_db * (x * x);
      const F64 floored = attenuation < floor_db ? attenuation : simd::Splat(floor_db);
      c = cone ? log2_pc - floored * log2_per_db : c;
    }
    return simd::Exp2(c + neg_half_alpha * log2_r2);
  }

  double log2_pc, log2_per_db, log2_pc_floor, rad_to_scaled, slope_db, floor_db, neg_half_alpha,
      cone_tan2;
};

// tau B log2(1 + serving / (interference + noise)) per lane.
FWUAV_SIMD_INLINE F64 RateLog2(F64 serving_w, F64 interference_w, double noise_w) {
  return simd::Log2(1.0 + serving_w / (interference_w + noise_w));
}

}  // namespace

void ReceivedPowersW(const ChannelParams& params, std::span<const double> user_x_m,
                     std::span<const double> user_y_m, double uav_x_m, double uav_y_m,
                     double uav_height_m, std::span<double> out_w) {
  const LinkConstants k(params);
  const double h = uav_height_m, h2 = h * h, cone_d2 = k.cone_tan2 * h2;
  const std::size_t n = user_x_m.size();
  for (std::size_t j = 0; j < n; j += kLanes) {
    const std::size_t lanes = std::min(kLanes, n - j);
    const bool full = lanes == kLanes;
    const F64 x = full ? simd::Load(&user_x_m[j]) : simd::LoadPartial(&user_x_m[j], lanes, kPadM);
    const F64 y = full ? simd::Load(&user_y_m[j]) : simd::LoadPartial(&user_y_m[j], lanes, kPadM);
    const F64 dx = x - uav_x_m, dy = y - uav_y_m;
    const F64 s = k.ReceivedW(dx * dx + dy * dy, h, h2, cone_d2);
    if (full) {
      simd::Store(&out_w[j], s);
    } else {
      simd::StorePartial(&out_w[j], s, lanes);
    }
  }
}

void ChannelStep(const ChannelParams& params, double timestep_s, std::span<const double> user_x_m,
                 std::span<const double> user_y_m, std::span<const double> uav_x_m,
                 std::span<const double> uav_y_m, std::span<const double> uav_height_m,
                 LinkWorkspace& workspace, std::span<double> throughput_bits,
                 std::span<std::int32_t> users_served) {
  const std::size_t n = user_x_m.size();
  const std::size_t u = uav_x_m.size();
  if (workspace.best_w.size() < n) workspace.Resize(n);
  const LinkConstants k(params);
  const double noise = params.noise_power_w;
  const double bits_per_log2 = timestep_s * params.bandwidth_hz;

  for (std::size_t j = 0; j < n; j += kLanes) {
    const std::size_t lanes = std::min(kLanes, n - j);
    const bool full = lanes == kLanes;
    const F64 x = full ? simd::Load(&user_x_m[j]) : simd::LoadPartial(&user_x_m[j], lanes, kPadM);
    const F64 y = full ? simd::Load(&user_y_m[j]) : simd::LoadPartial(&user_y_m[j], lanes, kPadM);
    F64 best = simd::Splat(-1.0), total = simd::Splat(0.0);
    I64 serving = simd::SplatI(0);
    for (std::size_t i = 0; i < u; ++i) {
      const double h = uav_height_m[i], h2 = h * h;
      const F64 dx = x - uav_x_m[i], dy = y - uav_y_m[i];
      const F64 s = k.ReceivedW(dx * dx + dy * dy, h, h2, k.cone_tan2 * h2);
      total = total + s;
      const I64 stronger = s > best;  // ties: the lower index stays
      best = stronger ? s : best;
      serving = stronger ? simd::SplatI(static_cast<std::int64_t>(i)) : serving;
    }
    const F64 bits = bits_per_log2 * RateLog2(best, total - best, noise);
    if (full) {
      simd::Store(&workspace.best_w[j], best);
      simd::Store(&workspace.total_w[j], total);
      simd::Store(&workspace.bits[j], bits);
    } else {
      simd::StorePartial(&workspace.best_w[j], best, lanes);
      simd::StorePartial(&workspace.total_w[j], total, lanes);
      simd::StorePartial(&workspace.bits[j], bits, lanes);
    }
    for (std::size_t l = 0; l < lanes; ++l) {
      workspace.serving[j + l] = static_cast<std::int32_t>(serving[l]);
    }
  }
  std::fill(throughput_bits.begin(), throughput_bits.end(), 0.0);
  std::fill(users_served.begin(), users_served.end(), 0);
  for (std::size_t j = 0; j < n; ++j) {
    throughput_bits[workspace.serving[j]] += workspace.bits[j];
    ++users_served[workspace.serving[j]];
  }
}

double StepBitsWithCandidate(const ChannelParams& params, double timestep_s,
                             std::span<const double> s_w, std::span<const double> total_others_w,
                             std::span<const double> best_others_w) {
  const double noise = params.noise_power_w;
  const std::size_t n = s_w.size();
  F64 sum = simd::Splat(0.0);
  for (std::size_t j = 0; j < n; j += kLanes) {
    const std::size_t lanes = std::min(kLanes, n - j);
    const bool full = lanes == kLanes;
    // Padded lanes: s = 0, total = 0, best = 0 gives log2(1 + 0) = 0 exactly.
    const F64 s = full ? simd::Load(&s_w[j]) : simd::LoadPartial(&s_w[j], lanes, 0.0);
    const F64 tot =
        full ? simd::Load(&total_others_w[j]) : simd::LoadPartial(&total_others_w[j], lanes, 0.0);
    const F64 best =
        full ? simd::Load(&best_others_w[j]) : simd::LoadPartial(&best_others_w[j], lanes, 0.0);
    const F64 serving = s > best ? s : best;
    sum = sum + RateLog2(serving, tot + s - serving, noise);
  }
  // Lanes summed in a fixed order.
  const double bits = ((sum[0] + sum[1]) + (sum[2] + sum[3])) + ((sum[4] + sum[5]) + (sum[6] + sum[7]));
  return bits * timestep_s * params.bandwidth_hz;
}

}  // namespace fwuav
