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

// Users per group: four vectors of eight, so that four independent chains interleave.
constexpr std::size_t kGroup = 4;
using P = simd::Pack<simd::F64, kGroup>;
using PI = simd::Pack<simd::I64, kGroup>;
using I32 = std::int32_t __attribute__((vector_size(32)));
constexpr std::size_t kLanes = P::kLanes;

// Padding coordinate of the lanes of a tail: far from every UAV (out of every cone) and finite.
constexpr double kPadM = 1e6;

FWUAV_SIMD_INLINE P LoadUsers(std::span<const double> v, std::size_t j, std::size_t lanes,
                              double pad) {
  return lanes == kLanes ? simd::Load<simd::F64, kGroup>(&v[j])
                         : simd::LoadPartial<kGroup>(&v[j], lanes, pad);
}
template <typename V, typename E>
FWUAV_SIMD_INLINE void StoreUsers(E* out, const simd::Pack<V, kGroup>& v, std::size_t lanes) {
  if (lanes == kLanes) {
    simd::Store(out, v);
  } else {
    simd::StorePartial(out, v, lanes);
  }
}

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
        neg_half_alpha_log2e(neg_half_alpha * std::numbers::log2e),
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

  // S for squared horizontal distances d2 from a UAV at height h (h2 = h^2, cone_d2 =
  // cone_tan2 h^2).
  FWUAV_SIMD_INLINE P ReceivedW(const P& d2, double h, double h2, double cone_d2) const {
    P k, ln_z;
    simd::Log2Parts(d2 + h2, k, ln_z);
    P c = simd::Splat<simd::F64, kGroup>(log2_pc_floor);
    if (simd::AnyLess(d2, cone_d2)) ConeGain(d2, h, cone_d2, c);
    // c - alpha/2 log2(r^2) = (c - alpha/2 k) - alpha/2 log2(e) ln z: the first sum is ready
    // before the logarithm's polynomial.
    return simd::Exp2((c + k * neg_half_alpha) + ln_z * neg_half_alpha_log2e);
  }

  // The lanes of c inside the cone get log2(p c) + mu_dB(theta) log2(10)/10. Out of line and
  // cold, so that the common path's registers need not make room for it.
  __attribute__((noinline, cold)) void ConeGain(const P& d2, double h, double cone_d2,
                                                 P& c) const {
    const P x = simd::Atan(simd::Sqrt(d2) / h) * rad_to_scaled;
    const P attenuation = simd::Min(x * x * slope_db, simd::Splat<simd::F64, kGroup>(floor_db));
    c = simd::Select(d2 < cone_d2, log2_pc - attenuation * log2_per_db, c);
  }

  double log2_pc, log2_per_db, log2_pc_floor, rad_to_scaled, slope_db, floor_db, neg_half_alpha,
      neg_half_alpha_log2e, cone_tan2;
};

// log2(1 + serving / (interference + noise)) per lane.
FWUAV_SIMD_INLINE P RateLog2(const P& serving_w, const P& interference_w, double noise_w) {
  return simd::Log2(serving_w / (interference_w + noise_w) + 1.0);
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
    const P dx = LoadUsers(user_x_m, j, lanes, kPadM) - uav_x_m;
    const P dy = LoadUsers(user_y_m, j, lanes, kPadM) - uav_y_m;
    StoreUsers(&out_w[j], k.ReceivedW(dx * dx + dy * dy, h, h2, cone_d2), lanes);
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
    const P x = LoadUsers(user_x_m, j, lanes, kPadM);
    const P y = LoadUsers(user_y_m, j, lanes, kPadM);
    P best = simd::Splat<simd::F64, kGroup>(-1.0), total = simd::Splat<simd::F64, kGroup>(0.0);
    PI serving = simd::Splat<simd::I64, kGroup>(0);
    for (std::size_t i = 0; i < u; ++i) {
      const double h = uav_height_m[i], h2 = h * h;
      const P dx = x - uav_x_m[i], dy = y - uav_y_m[i];
      const P s = k.ReceivedW(dx * dx + dy * dy, h, h2, k.cone_tan2 * h2);
      total = total + s;
      const PI stronger = s > best;  // ties: the lower index stays
      best = simd::Select(stronger, s, best);
      serving = simd::Select(stronger, simd::Splat<simd::I64, kGroup>(static_cast<std::int64_t>(i)),
                             serving);
    }
    StoreUsers(&workspace.best_w[j], best, lanes);
    StoreUsers(&workspace.total_w[j], total, lanes);
    StoreUsers(&workspace.bits[j], RateLog2(best, total - best, noise) * bits_per_log2, lanes);
    simd::Pack<I32, kGroup> serving32;
    for (std::size_t v = 0; v < kGroup; ++v) {
      serving32.v[v] = __builtin_convertvector(serving.v[v], I32);
    }
    StoreUsers(&workspace.serving[j], serving32, lanes);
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
  P sum = simd::Splat<simd::F64, kGroup>(0.0);
  for (std::size_t j = 0; j < n; j += kLanes) {
    const std::size_t lanes = std::min(kLanes, n - j);
    // Padded lanes: s = total = best = 0 gives log2(1 + 0) = 0 exactly.
    const P s = LoadUsers(s_w, j, lanes, 0.0);
    const P tot = LoadUsers(total_others_w, j, lanes, 0.0);
    const P best = LoadUsers(best_others_w, j, lanes, 0.0);
    const P serving = simd::Select(s > best, s, best);
    sum = sum + RateLog2(serving, tot + s - serving, noise);
  }
  // Lanes summed in a fixed order.
  double lane[kLanes];
  simd::Store(lane, sum);
  double bits = 0.0;
  for (double b : lane) bits += b;
  return bits * timestep_s * params.bandwidth_hz;
}

}  // namespace fwuav
