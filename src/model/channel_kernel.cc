// The channel step, model.md §3, on groups of 32 users with the fixed-sequence vector math of
// simd_math.h: the paper model's kernel and the rates of every model (the §11 models' powers:
// channel_model_kernel.cc).
//
// Per link i -> j, with d^2 = dx^2 + dy^2 and r^2 = d^2 + h^2:
//   S = p c 10^(mu_dB/10) (r^2)^(-alpha/2) = 2^y,  y = c' - alpha/2 log2(r^2),
//   c' = log2(p c) + mu_dB log2(10)/10,
// so one logarithm and one exponential per link. The antenna gain mu_dB = -min(floor, slope
// (theta/eta)^2) is at its floor for theta >= theta* = eta sqrt(floor/slope) (38.7 deg with the
// defaults), i.e. for d^2 >= tan^2(theta*) h^2 (d > 0.80 h): there c' is a constant and no angle
// is needed. Only a group with a user inside the cone computes the angle (Atan, out of line);
// with the paper's densities that is a few groups per UAV.
//
// Precision. Geometry (d^2 + h^2) and every sum (total and strongest power per user, SINR, the
// rate's log2, the oracle's sum of rates) are in double; the logarithm and exponential of the
// per-link power are in single precision (16 lanes per 64 bytes), with the exponent y split so
// that its large part stays exact: r^2 = 2^k z (k exact), c' = c_hi + c_lo and alpha/2 = a_hi +
// a_lo with c_hi, a_hi multiples of 2^-12, so that c_hi - k a_hi is exact in float and its
// rounding n1 and remainder too; only the remainder g = y - n1, |g| <= 1.5, carries float
// rounding errors, and 2^g = 2^n2 2^f, |f| <= 1/2. Error bound per link, u_f = 2^-24 (for
// alpha <= 4 and |c'| + alpha/2 |log2 r^2| < 2048, S > 2^-126 W; results beyond saturate):
//   r^2 to float                       (alpha/2) log2(e) u_f             in y
//   ln z = 2 atanh((z-1)/(z+1)), to s^9  (truncation 7.1e-10) + 1.73 u_f ln z, times alpha/2 log2 e
//   g: products and sums                 ~2.6 u_f                          in y
//   2^f, Taylor to degree 7 in f ln 2    (truncation 7.6e-9) + 5.5 u_f     relative
// in all, with alpha = 2.1, |error of y| <= 6.8 u_f and the relative error of S <= 6.2e-7
// (measured over 5.1 M random links, d in 1 cm..50 km, h in 20..300 m: max 2.7e-7, rms 5.6e-8,
// mean -1.2e-9). A rate log2(1 + SINR) inherits at most twice the relative error of the powers;
// the errors are unbiased, and over an episode they average out: per-episode throughput and EE
// within 2e-9 of the scalar double-precision reference (ReceivedPowerW, libm) over 100 random
// trials (channel_kernel_test.cc; the bound is 1e-6).
//
// Why hand-written: the loop used to be compiled with -ffast-math so that GCC called glibc's
// libmvec (atan, exp, log) in double precision, and -O0 builds (scalar libm) differed from -O3
// builds in the last bits. Here every operation is spelt out on explicit lanes (no
// auto-vectorisation, no fast-math, -ffp-contract=off, see CMakeLists.txt), so Debug, Release
// and sanitizer builds give the same bits (golden test in channel_kernel_test.cc). Measured on
// the project's AMD EPYC (Zen 5) VM: 4x the libmvec kernel's links per second in
// BM_EnvStep/uavs:20 (README.md "Performance"). What made the difference: single precision
// (half the instructions per link); no angle outside the cone; and software pipelining (the
// logarithm of UAV i + 1 is computed beside the exponential of UAV i), because one link's
// dependency chain (~100 cycles) is longer than the out-of-order window can hide.
//
// Users are taken 32 at a time in the outer loop and UAVs in the inner loop, so that the users'
// best/total/serving stay in registers across all UAVs and the user coordinates are read once
// per step; a tail of fewer than 32 users runs on padded lanes that are never stored.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "model/antenna.h"
#include "model/channel.h"
#include "model/channel_model_kernel.h"
#include "model/simd_math.h"

namespace fwuav {

namespace {

// Users per group: 32, as four 64-byte vectors of eight doubles (two of sixteen floats), so that
// independent chains interleave, held in this machine's native registers (simd::F64N: four
// registers with AVX-512, eight with AVX2, sixteen with SSE2). The lanes and every per-lane
// operation are the same whatever the width, so is every result: GCC lowers 64-byte vectors
// without AVX-512 through the stack and scalar conversions, which made this kernel ~2x slower
// on AVX2 than the native width (README.md, "Performance").
constexpr std::size_t kGroup = 4;  // [64-byte vectors]
constexpr std::size_t kGroupVectors = kGroup * 64 / simd::kNativeBytes;
using V = simd::F64N;
using P = simd::Pack<V, kGroupVectors>;
using PI = simd::Pack<simd::I64N, kGroupVectors>;
using F32V = simd::F32Of<V>;   // floats in a native register
using I32V = simd::I32WOf<V>;  // 32-bit integers in a native register
using U32V = simd::U32WOf<V>;
using I32 = simd::I32Of<V>;  // 32-bit integers of V's lane count (the serving index)
constexpr std::size_t kLanes = P::kLanes;
static_assert(kLanes == 32);

using channel_kernel::HighPart;
using channel_kernel::kPadM;

FWUAV_SIMD_INLINE P LoadUsers(std::span<const double> v, std::size_t j, std::size_t lanes,
                              double pad) {
  return lanes == kLanes ? simd::Load<V, kGroupVectors>(&v[j])
                         : simd::LoadPartial<kGroupVectors, V>(&v[j], lanes, pad);
}
template <typename W, typename E>
FWUAV_SIMD_INLINE void StoreUsers(E* out, const simd::Pack<W, kGroupVectors>& v,
                                  std::size_t lanes) {
  if (lanes == kLanes) {
    simd::Store(out, v);
  } else {
    simd::StorePartial(out, v, lanes);
  }
}

using PF = simd::Pack<F32V, kGroupVectors / 2>;

// The per-link constants of the formula above.
struct LinkConstants {
  explicit LinkConstants(const ChannelParams& params)
      : log2_pc(std::log2(params.tx_power_w * LinearFromDb(params.near_field_loss_db))),
        log2_per_db(std::numbers::ln10 / 10.0 / std::numbers::ln2),
        rad_to_scaled((180.0 / std::numbers::pi) / params.beamwidth_deg),
        slope_db(params.gain_slope_db),
        floor_db(params.gain_floor_db),
        cone_tan2(ConeTan2(params)) {
    floor_c = log2_pc - params.gain_floor_db * log2_per_db;
    floor_c_hi = static_cast<float>(HighPart(floor_c));
    floor_c_lo = static_cast<float>(floor_c - HighPart(floor_c));
    const double nha = -params.pathloss_exponent / 2.0;
    nha_hi = static_cast<float>(HighPart(nha));
    nha_lo = static_cast<float>(nha - HighPart(nha));
    nha_log2e = static_cast<float>(nha * std::numbers::log2e);
  }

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

  // S = 2^y for squared horizontal distances d2 from a UAV at height h (h2 = h^2, cone_d2 =
  // cone_tan2 h^2), in two stages so that callers can overlap the second stage of one group
  // with the first of the next (software pipelining: the chain of one group is too long for the
  // out-of-order window to hide).
  struct Exponent {
    PF g;   // y - n1, |g| <= 1.5
    PF t1;  // n1 + 1.5 * 2^23 (n1 = round of the large part of y)
  };
  FWUAV_SIMD_INLINE Exponent Stage1(const P& d2, double h, double h2, double cone_d2) const {
    PF c_hi = simd::Splat<F32V, kGroupVectors / 2>(floor_c_hi);
    PF c_lo = simd::Splat<F32V, kGroupVectors / 2>(floor_c_lo);
    if (simd::AnyLess(d2, cone_d2)) ConeGain(d2, h, cone_d2, c_hi, c_lo);
    // (The operations of simd::LnSplitFloat, RoundExponent and Exp2FloatFinish, spelt out here:
    // through those functions GCC 12 kept fewer of this loop's registers, 1.35x the cycles per
    // link on Zen 3, measured 2026-12-24.)
    const PF r2 = simd::Narrow(d2 + h2);
    // r2 = 2^k z, z in [sqrt(1/2), sqrt(2)); ln z = 2 atanh(s), s = (z - 1)/(z + 1).
    const simd::Pack<U32V, kGroupVectors / 2> ix = simd::BitCast<U32V>(r2);
    const simd::Pack<U32V, kGroupVectors / 2> tmp = ix - 0x3f3504f3u;
    const PF k = simd::IntToFloat(simd::BitCast<I32V>(tmp) >> 23);
    const PF z = simd::BitCast<F32V>(ix - (tmp & 0xff800000u));
    const PF s = (z - 1.0f) / (z + 1.0f);
    const PF w = s * s;
    const PF w2 = w * w;
    const PF a0 = w * 0x1.555556p-1f + 2.0f;
    const PF a1 = w * 0x1.24924ap-2f + 0x1.99999ap-2f;
    const PF ln_z = s * ((w2 * 0x1.c71c72p-3f + a1) * w2 + a0);
    // y = c - alpha/2 k - alpha/2 log2(e) ln z = n1 + g: the large part c_hi + k nha_hi is
    // exact in float, its rounding n1 and remainder too.
    const PF large = k * nha_hi + c_hi;
    const PF t1 = large + kShifterF;
    return {((large - (t1 - kShifterF)) + (k * nha_lo + c_lo)) + ln_z * nha_log2e, t1};
  }
  // 2^y = 2^(n1 + n2) 2^f, n2 = round(g), |f| <= 1/2, by Taylor to degree 7 in f ln 2.
  FWUAV_SIMD_INLINE P Stage2(const Exponent& e) const {
    constexpr std::int32_t kShifterBits = 0x4b400000;
    const PF t2 = e.g + kShifterF;
    const PF f = e.g - (t2 - kShifterF);
    const PF f2 = f * f;
    const PF e0 = f * 0x1.62e430p-1f + 1.0f;
    const PF e1 = f * 0x1.c6b08ep-5f + 0x1.ebfbe0p-3f;
    const PF e2 = f * 0x1.5d87fep-10f + 0x1.3b2ab6p-7f;
    const PF e3 = f * 0x1.ffcbfcp-17f + 0x1.430912p-13f;
    const PF q = (e3 * f2 + e2) * (f2 * f2) + (e1 * f2 + e0);
    simd::Pack<I32V, kGroupVectors / 2> n =
        (simd::BitCast<I32V>(e.t1) - kShifterBits) + (simd::BitCast<I32V>(t2) - kShifterBits);
    for (std::size_t v = 0; v < kGroupVectors / 2; ++v) {
      n.v[v] = n.v[v] < -126 ? -126 : n.v[v];
      n.v[v] = n.v[v] > 127 ? 127 : n.v[v];
    }
    return simd::Widen(q * simd::BitCast<F32V>((n + 127) << 23));
  }
  static constexpr float kShifterF = 0x1.8p23f;

  // The lanes of c inside the cone get log2(p c) + mu_dB(theta) log2(10)/10. Out of line, so
  // that the common path's registers need not make room for it.
  __attribute__((noinline)) void ConeGain(const P& d2, double h, double cone_d2, PF& c_hi,
                                          PF& c_lo) const {
    const P x = simd::Atan(simd::Sqrt(d2) / h) * rad_to_scaled;
    const P attenuation = simd::Min(x * x * slope_db, simd::Splat<V, kGroupVectors>(floor_db));
    // Out of the cone, the floor: the same hi and lo as the common path's.
    const P c = simd::Select(d2 < cone_d2, log2_pc - attenuation * log2_per_db,
                             simd::Splat<V, kGroupVectors>(floor_c));
    double lanes[kLanes];
    simd::Store(lanes, c);
    double hi[kLanes], lo[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) {
      hi[l] = HighPart(lanes[l]);
      lo[l] = lanes[l] - hi[l];
    }
    c_hi = simd::Narrow(simd::Load<V, kGroupVectors>(hi));
    c_lo = simd::Narrow(simd::Load<V, kGroupVectors>(lo));
  }

  double log2_pc, log2_per_db, rad_to_scaled, slope_db, floor_db, cone_tan2, floor_c;
  float floor_c_hi, floor_c_lo, nha_hi, nha_lo, nha_log2e;
};

// The paper kernel's constants for `p`: an isotropic antenna is the pattern with no attenuation
// (floor 0 dB: no angle, c' = log2(p c) everywhere); the default cone takes `p` as it is.
ChannelParams PaperKernelParams(const ChannelParams& p) {
  if (p.antenna != AntennaPattern::kIsotropic) return p;
  ChannelParams q = p;
  q.gain_floor_db = 0.0;
  return q;
}

// The constants of `params`, kept per thread for the last parameters seen: the oracle calls
// ReceivedPowersW with a few hundred users at a time, and the constants cost a tan, a log2 and a
// pow (~10 % of its time at U = 2). The parameters are validated here, once per change.
const LinkConstants& ConstantsFor(const ChannelParams& params) {
  // (channel_params.h asserts that ChannelParams has no padding, so bytes equal = values equal.)
  thread_local ChannelParams cached_params;
  thread_local std::optional<LinkConstants> cached;
  if (!cached || std::memcmp(&cached_params, &params, sizeof params) != 0) {
    ValidateChannelParams(params);
    cached.emplace(PaperKernelParams(params));
    cached_params = params;
  }
  return *cached;
}

// log2(1 + serving / (interference + noise)) per lane, first stage (see simd::Log2Start).
FWUAV_SIMD_INLINE simd::Log2Split<kGroupVectors, V> RateStart(const P& serving_w,
                                                              const P& interference_w,
                                                              double noise_w) {
  return simd::Log2Start(serving_w / (interference_w + noise_w) + 1.0);
}

// Per-UAV sums of the users' bits and counts, in user order.
void SumPerUav(const LinkWorkspace& workspace, std::size_t n, std::span<double> throughput_bits,
               std::span<std::int32_t> users_served) {
  std::fill(throughput_bits.begin(), throughput_bits.end(), 0.0);
  std::fill(users_served.begin(), users_served.end(), 0);
  for (std::size_t j = 0; j < n; ++j) {
    throughput_bits[workspace.serving[j]] += workspace.bits[j];
    ++users_served[workspace.serving[j]];
  }
}

}  // namespace

double channel_kernel::ConeTan2(const ChannelParams& p) { return LinkConstants::ConeTan2(p); }

void ReceivedPowersW(const ChannelParams& params, std::span<const double> user_x_m,
                     std::span<const double> user_y_m, double uav_x_m, double uav_y_m,
                     double uav_height_m, std::span<double> out_w) {
  if (params.model != ChannelModel::kPaper) {
    channel_kernel::ModelReceivedPowersW(params, user_x_m, user_y_m, uav_x_m, uav_y_m, uav_height_m,
                                         out_w);
    return;
  }
  const LinkConstants& k = ConstantsFor(params);
  const double h = uav_height_m, h2 = h * h, cone_d2 = k.cone_tan2 * h2;
  const std::size_t n = user_x_m.size();
  auto stage1 = [&](std::size_t j) FWUAV_SIMD_LAMBDA_INLINE {
    const std::size_t lanes = std::min(kLanes, n - j);
    const P dx = LoadUsers(user_x_m, j, lanes, kPadM) - uav_x_m;
    const P dy = LoadUsers(user_y_m, j, lanes, kPadM) - uav_y_m;
    return k.Stage1(dx * dx + dy * dy, h, h2, cone_d2);
  };
  if (n == 0) return;
  // Group j's second stage runs beside group j + 1's first.
  LinkConstants::Exponent e = stage1(0);
  for (std::size_t j = 0; j < n; j += kLanes) {
    const std::size_t next = j + kLanes;
    const LinkConstants::Exponent e_next = next < n ? stage1(next) : e;
    StoreUsers(&out_w[j], k.Stage2(e), std::min(kLanes, n - j));
    e = e_next;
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
  const double noise = params.noise_power_w;
  const double bits_per_log2 = timestep_s * params.bandwidth_hz;

  if (params.model != ChannelModel::kPaper) {
    channel_kernel::ModelChannelStep(params, timestep_s, user_x_m, user_y_m, uav_x_m, uav_y_m,
                                     uav_height_m, workspace);
    SumPerUav(workspace, n, throughput_bits, users_served);
    return;
  }
  const LinkConstants& k = ConstantsFor(params);

  for (std::size_t j = 0; j < n; j += kLanes) {
    const std::size_t lanes = std::min(kLanes, n - j);
    const P x = LoadUsers(user_x_m, j, lanes, kPadM);
    const P y = LoadUsers(user_y_m, j, lanes, kPadM);
    P best = simd::Splat<V, kGroupVectors>(-1.0), total = simd::Splat<V, kGroupVectors>(0.0);
    PI serving = simd::Splat<simd::I64N, kGroupVectors>(0);
    auto stage1 = [&](std::size_t i) FWUAV_SIMD_LAMBDA_INLINE {
      const double h = uav_height_m[i], h2 = h * h;
      const P dx = x - uav_x_m[i], dy = y - uav_y_m[i];
      return k.Stage1(dx * dx + dy * dy, h, h2, k.cone_tan2 * h2);
    };
    // UAV i's second stage runs beside UAV i + 1's first.
    LinkConstants::Exponent e = u > 0 ? stage1(0) : LinkConstants::Exponent{};
    for (std::size_t i = 0; i < u; ++i) {
      const LinkConstants::Exponent e_next = i + 1 < u ? stage1(i + 1) : e;
      const P s = k.Stage2(e);
      e = e_next;
      total = total + s;
      // Ties: the lower index stays. `auto`: a comparison's mask is I64N's Pack with GCC, another
      // 64-bit integer vector with Clang (Select takes either).
      const auto stronger = s > best;
      best = simd::Select(stronger, s, best);
      serving = simd::Select(
          stronger, simd::Splat<simd::I64N, kGroupVectors>(static_cast<std::int64_t>(i)), serving);
    }
    StoreUsers(&workspace.best_w[j], best, lanes);
    StoreUsers(&workspace.total_w[j], total, lanes);
    StoreUsers(&workspace.bits[j],
               simd::Log2Finish(RateStart(best, total - best, noise)) * bits_per_log2, lanes);
    simd::Pack<I32, kGroupVectors> serving32;
    for (std::size_t v = 0; v < kGroupVectors; ++v) {
      serving32.v[v] = __builtin_convertvector(serving.v[v], I32);
    }
    StoreUsers(&workspace.serving[j], serving32, lanes);
  }
  SumPerUav(workspace, n, throughput_bits, users_served);
}

double StepBitsWithCandidate(const ChannelParams& params, double timestep_s,
                             std::span<const double> s_w, std::span<const double> total_others_w,
                             std::span<const double> best_others_w) {
  const double noise = params.noise_power_w;
  const std::size_t n = s_w.size();
  P sum = simd::Splat<V, kGroupVectors>(0.0);
  auto start = [&](std::size_t j) FWUAV_SIMD_LAMBDA_INLINE {
    const std::size_t lanes = std::min(kLanes, n - j);
    // Padded lanes: s = total = best = 0 gives log2(1 + 0) = 0 exactly.
    const P s = LoadUsers(s_w, j, lanes, 0.0);
    const P tot = LoadUsers(total_others_w, j, lanes, 0.0);
    const P best = LoadUsers(best_others_w, j, lanes, 0.0);
    const P serving = simd::Select(s > best, s, best);
    return RateStart(serving, tot + s - serving, noise);
  };
  if (n > 0) {
    // Group j's polynomial runs beside group j + 1's divisions.
    simd::Log2Split<kGroupVectors, V> split = start(0);
    for (std::size_t j = 0; j < n; j += kLanes) {
      const simd::Log2Split<kGroupVectors, V> next = j + kLanes < n ? start(j + kLanes) : split;
      sum = sum + simd::Log2Finish(split);
      split = next;
    }
  }
  // Lanes summed in a fixed order.
  double lane[kLanes];
  simd::Store(lane, sum);
  double bits = 0.0;
  for (double b : lane) bits += b;
  return bits * timestep_s * params.bandwidth_hz;
}

}  // namespace fwuav
