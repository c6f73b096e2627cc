// The vectorised kernels of the §11 channel models (docs/model.md §11): al-hourani, 3gpp-uma-av
// and 3gpp-umi-av with the db-mean, power-mean and sampled LoS modes, behind channel.h's
// ReceivedPowersW and ChannelStep (channel_kernel.cc hands them every params.model but the
// paper's). The same conventions as the paper's kernel in channel_kernel.cc: explicit lanes
// (simd_pack.h, simd_math.h), no fast-math, -ffp-contract=off, so every build type gives the same
// bits (golden hashes in channel_models_test.cc).
#include "model/channel_model_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "model/air_to_ground.h"
#include "model/antenna.h"
#include "model/channel.h"
#include "model/channel_draws.h"
#include "model/simd_math.h"

namespace fwuav::channel_kernel {

namespace {

// x as floats hi + lo, hi = HighPart(x) (exact in float for |x| < 2^11), lo = x - hi rounded.
struct SplitF {
  float hi = 0.0f, lo = 0.0f;
  SplitF() = default;
  explicit SplitF(double x)
      : hi(static_cast<float>(HighPart(x))), lo(static_cast<float>(x - HighPart(x))) {}
};

// ---- The §11 models (al-hourani, 3gpp-uma-av, 3gpp-umi-av) ----
//
// The db-mean and power-mean kernels compute each link in single precision with the large parts
// of the exponents exact (ModelPowersFloat, below); the sampled kernels in double precision, with
// the fixed-sequence functions of simd_math.h (the short series Log2Short, Exp2Short; Sqrt). Both
// on the machine's native registers (simd::F64N: 4 doubles with AVX2, 8 with AVX-512, as the
// paper's kernel; the lane width changes no result). One template instance per (model, LoS mode,
// antenna), chosen by one switch per call (DispatchModel): no branch on the model in the loops.
//
// In log2 units (k = log2(10)/10 per dB, l = log2 d3D^2 = log2(d^2 + h^2)), a path loss
// A + B log10(d3D) dB is the gain -A k - (B / 20) l, since log10 d3D = log10(2) l / 2 and
// log10(2) log2(10) = 1. With base = log2 p + mu_dB k (mu_dB = 0 for the isotropic antenna):
//   3GPP db-mean:     S = 2^(base + P g_LoS + (1 - P) g_NLoS)
//   3GPP power-mean:  S = P 2^(base + g_LoS) + (1 - P) 2^(base + g_NLoS)
// with the height terms (log10 of the clamped h, d1, p1, the slopes B / 20) once per UAV, and per
// link l, d = sqrt(d^2) and P = q + 2^(-d log2(e) / p1) (1 - q), q = d1 / max(d, d1), which is
// exactly 1 for d <= d1. UMi's maxima of losses are minima of gains.
// Al-Hourani's free-space term is 1 / d3D^2 exactly, so no logarithm: with the constant
// D = (eta_NLoS - eta_LoS) k,
//   db-mean:          S = 2^(base + P D - (FSPL(1 m) + eta_NLoS) k) / r^2
//   power-mean:       S = 2^(base - (FSPL(1 m) + eta_NLoS) k) (1 + P (2^D - 1)) / r^2
//                     (the exponential is a constant with the isotropic antenna)
// and P = 1 / (1 + 2^(log2 a + a b log2(e) - b log2(e) theta_e)), theta_e = 90 - atan(d / h)
// in degrees, for every link (with it the cone's gain). The 3GPP models compute the cone's angle
// only for groups with a user inside the cone, as the paper's kernel does (outside, the gain's
// min gives the floor exactly, so the shortcut changes no value).
//
// The precision of each kernel is written at its code (ModelPowersFloat, SampledPowers).

constexpr double kLog2PerDb = std::numbers::ln10 / 10.0 / std::numbers::ln2;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct ModelConstants {
  explicit ModelConstants(const ChannelParams& p)
      : log2_p(std::log2(p.tx_power_w)),
        rad_to_scaled(kDegPerRad / p.beamwidth_deg),
        slope_db(p.gain_slope_db),
        floor_db(p.gain_floor_db),
        cone_tan2(p.antenna == AntennaPattern::kCone ? ConeTan2(p) : -1.0) {
    floor_base = log2_p - floor_db * kLog2PerDb;
    const double lg_fc = std::log10(p.carrier_ghz);
    const double lg_fs = std::log10(40.0 * std::numbers::pi * p.carrier_ghz / 3.0);
    if (p.model == ChannelModel::kAlHourani) {
      const AlHouraniFit fit = AlHouraniFitOf(p.environment);
      const double fs1m = FreeSpaceLossAt1mDb(p.carrier_ghz);
      ah_g_nlos0 = -(fs1m + fit.eta_nlos_db) * kLog2PerDb;
      ah_dlos = (fit.eta_nlos_db - fit.eta_los_db) * kLog2PerDb;
      ah_rho_m1 = std::pow(10.0, (fit.eta_nlos_db - fit.eta_los_db) / 10.0) - 1.0;
      ah_c0 = std::log2(fit.a) + fit.a * fit.b * std::numbers::log2e;
      ah_b = fit.b * std::numbers::log2e;
      ah_isotropic_power_mean = std::exp2(log2_p + ah_g_nlos0);
    } else if (p.model == ChannelModel::kUmaAv) {
      a_los = -(28.0 + 20.0 * lg_fc) * kLog2PerDb;
      a_nlos = -(-17.5 + 20.0 * lg_fs) * kLog2PerDb;
    } else {
      a_fs = -(20.0 * lg_fs) * kLog2PerDb;
      a_los = -(30.9 + 20.0 * lg_fc) * kLog2PerDb;
      a_nlos = -(32.4 + 20.0 * lg_fc) * kLog2PerDb;
    }
    SplitForFloat();
  }

  double log2_p, rad_to_scaled, slope_db, floor_db, cone_tan2, floor_base;
  // Al-Hourani: g_NLoS = ah_g_nlos0 - l, g_LoS = g_NLoS + ah_dlos, 2^ah_dlos - 1, and P's
  // exponent ah_c0 - ah_b theta_e.
  double ah_g_nlos0 = 0.0, ah_dlos = 0.0, ah_rho_m1 = 0.0, ah_c0 = 0.0, ah_b = 0.0;
  double ah_isotropic_power_mean = 0.0;  // p 10^(-(FSPL(1 m) + eta_NLoS)/10) [W m^2]
  // 3GPP: the constant gains [log2 units] (UMi: free space, LoS and NLoS fits).
  double a_fs = 0.0, a_los = 0.0, a_nlos = 0.0;
  // The same, split for the single-precision kernels (ModelPowersFloat): the base out of the
  // cone and with the isotropic antenna; Al-Hourani's g_NLoS - ... (ah_g_nlos0), the LoS gap
  // (ah_dlos), P's exponent E = ah_e_c + ah_e_b theta (theta off the vertical [rad]).
  SplitF base_floor, base_iso, f_a_fs, f_a_los, f_a_nlos, f_ah_g_nlos0, f_ah_dlos, f_ah_e_c;
  SplitF f_ah_e_b;
  float f_ah_rho_m1 = 0.0f, f_ah_isotropic_power_mean = 0.0f;
  void SplitForFloat() {
    base_floor = SplitF(floor_base);
    base_iso = SplitF(log2_p);
    f_a_fs = SplitF(a_fs);
    f_a_los = SplitF(a_los);
    f_a_nlos = SplitF(a_nlos);
    f_ah_g_nlos0 = SplitF(ah_g_nlos0);
    f_ah_dlos = SplitF(ah_dlos);
    f_ah_e_c = SplitF(ah_c0 - 90.0 * ah_b);  // E = ah_c0 - ah_b (90 - theta [deg])
    f_ah_e_b = SplitF(ah_b * kDegPerRad);
    f_ah_rho_m1 = static_cast<float>(ah_rho_m1);
    f_ah_isotropic_power_mean = static_cast<float>(ah_isotropic_power_mean);
  }
};

// One UAV's terms of a §11 model, from its height h.
struct UavTerms {
  double h, h2, inv_h, cone_d2;
  bool all_los = false;   // UMa-AV above 100 m: P = 1
  double d1 = 0.0;        // 3GPP: P = 1 within d1 [m]
  double neg_rate = 0.0;  // 3GPP: -log2(e) / p1 [1/m]
  double b_los = 0.0;     // 3GPP: slopes of the gains in l [-]
  double b_nlos = 0.0;
  bool umi_fits = false;  // UMi-AV: PL_LoS, PL_NLoS are their fits at every link (below)
  UavTerms() = default;
  UavTerms(ChannelModel model, const ModelConstants& c, double height_m)
      : h(height_m),
        h2(height_m * height_m),
        inv_h(1.0 / height_m),
        cone_d2(c.cone_tan2 * h2),
        f_h(static_cast<float>(height_m)),
        f_h2(static_cast<float>(h2)) {
    if (model == ChannelModel::kAlHourani) return;
    const double lh = std::log10(std::clamp(height_m, 22.5, 300.0));
    double p1;
    if (model == ChannelModel::kUmaAv) {
      all_los = std::clamp(height_m, 22.5, 300.0) > 100.0;
      d1 = std::max(460.0 * lh - 700.0, 18.0);
      p1 = 4300.0 * lh - 3800.0;
      b_los = -22.0 / 20.0;
      b_nlos = -(46.0 - 7.0 * lh) / 20.0;
    } else {
      d1 = std::max(294.05 * lh - 432.94, 18.0);
      p1 = 233.98 * lh - 0.95;
      b_los = -(22.25 - 0.5 * lh) / 20.0;
      b_nlos = -(43.2 - 7.6 * lh) / 20.0;
    }
    neg_rate = -std::numbers::log2e / p1;
    if (model == ChannelModel::kUmiAv) {
      // UMi's maxima are decided by the UAV's height alone above ~10 m: with every gain linear
      // in l = log2 d3D^2, PL_NLoS's fit minus PL_LoS's, and that minus free space, grow with l
      // (slopes b_LoS - b_NLoS, -1 - b_LoS > 0 over the clamped heights), so if both exceed a
      // margin at the nearest link (d3D = h: l = log2 h^2) they do at every link, where the
      // kernel's comparisons (rounding ~1e-5 log2 units) would pick the fits. The margin keeps
      // the shortcut's bits those of the comparisons (golden hashes unchanged).
      constexpr double kMarginLog2 = 1e-3;
      const double l_min = std::log2(h2);
      const double los_slope = -1.0 - b_los, nlos_slope = b_los - b_nlos;
      umi_fits = los_slope >= 0.0 && nlos_slope >= 0.0 &&
                 (c.a_fs - c.a_los) + los_slope * l_min > kMarginLog2 &&
                 (c.a_los - c.a_nlos) + nlos_slope * l_min > kMarginLog2;
    }
    f_b_los = SplitF(b_los);
    f_b_nlos = SplitF(b_nlos);
    f_b_los_log2e = static_cast<float>(b_los * std::numbers::log2e);
    f_b_nlos_log2e = static_cast<float>(b_nlos * std::numbers::log2e);
    f_d1 = static_cast<float>(d1);
    f_neg_rate = static_cast<float>(neg_rate);
  }
  // For ModelPowersFloat: the slopes split (hi + lo) and times log2(e), d1, the rate, h.
  SplitF f_b_los, f_b_nlos;
  float f_b_los_log2e = 0.0f, f_b_nlos_log2e = 0.0f, f_d1 = 0.0f, f_neg_rate = 0.0f;
  float f_h = 0.0f, f_h2 = 0.0f;
};

// log2 p + mu_dB k for the lanes of a group with a user inside the cone (3GPP models). Out of
// line, like channel_kernel.cc's LinkConstants::ConeGain.
template <std::size_t K>
__attribute__((noinline)) simd::Pack<simd::F64N, K> ConeBase(const ModelConstants& c,
                                                             const UavTerms& u,
                                                             const simd::Pack<simd::F64N, K>& d2) {
  const simd::Pack<simd::F64N, K> x = simd::Atan(simd::Sqrt(d2) * u.inv_h) * c.rad_to_scaled;
  return c.log2_p -
         simd::Min(x * x * c.slope_db, simd::Splat<simd::F64N, K>(c.floor_db)) * kLog2PerDb;
}

// ---- The single-precision db-mean and power-mean kernels ----
//
// The formulas above with the per-link transcendental work on floats (twice the lanes per
// register), d^2 in double, converted once (d3D^2 = d^2 + h^2 in float), and the large terms of
// an exponent kept exact as in the paper's kernel: an exponent y is a pair (large, small), large
// a multiple of 2^-12 below 2^9 (exact in float, as is its rounding n1 and remainder:
// RoundExponent), small of magnitude below ~10 carrying the rounding errors. With r^2 = 2^k z
// (LnSplitFloat: k exact), a 3GPP gain A + B l (l = log2 r^2 = k + log2 z) is large = A_hi +
// k B_hi, small = A_lo + k B_lo + B log2(e) ln z, where A_hi, B_hi are multiples of 2^-12
// (|k| <= 64, |B| < 4); the constants' float pairs hi + lo (SplitF) keep every power unbiased.
// The db-mean models' P x gap (P in [0, 1], |gap| <= ~15 log2 units at the ranges flown) joins
// the small part by one FMA; the power-mean 3GPP models use 2^y_NLoS (1 + P (2^gap - 1)), one
// exponential of the full exponent and one of the gap.
//
// Precision per power, relative to the double formula (u_f = 2^-24): the exponent's rounding a
// few u_f of the small part (~10 u_f with the FMA's P gap), from ln z and r^2's conversion as in
// the paper kernel's analysis times B <= 2.3, and 2^f's 7.6e-9 + 5.5 u_f; and P_LoS's own error
// in float, which the db-mean models multiply by the LoS/NLoS gap: P is within ~3 u_f for 3GPP;
// for Al-Hourani P's exponent E = c + b theta is steep (b up to 36 per radian, suburban) and
// theta's float error (~1 u_f pi/2 absolute; unbiased: AtanRatioFloat) moves P by up to b/4 ln 2
// of that. Measured over 24 variants x 300 random layouts (channel_models_test.cc): at most
// 2.34e-6 relative (Al-Hourani suburban db-mean; 3GPP <= 9.2e-7), mean error within 3.2e-8 per
// variant; per episode <= 7.5e-8 (asserted: 4e-6 per power, 1e-6 per episode). The double
// version of the same formulas (short series, 2.6e-8 per power) ran at 0.34-0.40 of the paper
// kernel's links per second on Zen 3, this one at ~0.5-0.6 (README.md "Performance").
template <std::size_t K>
struct FloatExponent {
  simd::Pack<simd::F32Of<simd::F64N>, K> large, small;
};
template <std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<simd::F32Of<simd::F64N>, K> Exp2Of(const FloatExponent<K>& y) {
  const simd::ExponentParts<simd::F32Of<simd::F64N>, K> e = simd::RoundExponent(y.large);
  return simd::Exp2FloatFinish(e.remainder + y.small, e.t1);
}

// The base log2 p + mu_dB k of a group with a user in the cone, in double (ConeBase), split per
// lane into hi (a multiple of 2^-12) and lo.
template <std::size_t K>
__attribute__((noinline)) void ConeBaseSplit(const ModelConstants& c, const UavTerms& u,
                                             const simd::Pack<simd::F64N, K>& d2,
                                             simd::Pack<simd::F32Of<simd::F64N>, K / 2>& hi,
                                             simd::Pack<simd::F32Of<simd::F64N>, K / 2>& lo) {
  using Q = simd::Pack<simd::F64N, K>;
  constexpr double kShifter12 = 0x1.8p40;  // ulp 2^-12: rounds to the nearest multiple (even)
  const Q base = ConeBase<K>(c, u, d2);
  const Q base_hi = (base + kShifter12) - kShifter12;
  hi = simd::Narrow(base_hi);
  lo = simd::Narrow(base - base_hi);
}

// Received powers [W] of a group of users at squared horizontal distances d2 from one UAV, in
// single precision (above).
template <ChannelModel M, LosMode L, AntennaPattern A, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<simd::F64N, K> ModelPowersFloat(const ModelConstants& c,
                                                             const UavTerms& u,
                                                             const simd::Pack<simd::F64N, K>& d2) {
  static_assert(L == LosMode::kDbMean || L == LosMode::kPowerMean);
  using F = simd::F32Of<simd::F64N>;
  using QF = simd::Pack<F, K / 2>;
  auto splat = [](float x) FWUAV_SIMD_LAMBDA_INLINE { return simd::Splat<F, K / 2>(x); };
  QF base_hi, base_lo;
  if constexpr (A == AntennaPattern::kIsotropic) {
    base_hi = splat(c.base_iso.hi);
    base_lo = splat(c.base_iso.lo);
  } else {
    base_hi = splat(c.base_floor.hi);
    base_lo = splat(c.base_floor.lo);
    if (simd::AnyLess(d2, u.cone_d2)) ConeBaseSplit<K>(c, u, d2, base_hi, base_lo);
  }
  // d^2 to float, d3D^2 = d^2 + h^2 in float (relative error <= 1.5 u_f; one conversion).
  const QF d2f = simd::Narrow(d2);
  const QF r2 = d2f + u.f_h2;
  if constexpr (M == ChannelModel::kAlHourani) {
    const QF theta = simd::AtanRatioFloat(simd::Sqrt(d2f), splat(u.f_h));
    // P = 1 / e1, e1 = 1 + 2^E, E = c + b theta; 1 / d3D^2 and P from one division.
    const QF e1 = simd::Exp2Float(simd::Fma(theta, splat(c.f_ah_e_b.hi), splat(c.f_ah_e_c.hi)) +
                                  simd::Fma(theta, splat(c.f_ah_e_b.lo), splat(c.f_ah_e_c.lo))) +
                  1.0f;
    if constexpr (L == LosMode::kDbMean) {
      const QF inv = 1.0f / (e1 * r2);
      const QF p = inv * r2;
      // y = base + g_NLoS0 + P D: P D (|P D| <= ~7) joins the small part (D = hi + lo: one
      // float would bias every power by up to ~2e-7).
      const FloatExponent<K / 2> y{
          base_hi + c.f_ah_g_nlos0.hi,
          simd::Fma(p, splat(c.f_ah_dlos.hi),
                    simd::Fma(p, splat(c.f_ah_dlos.lo), base_lo + c.f_ah_g_nlos0.lo))};
      return simd::Widen(Exp2Of(y) * (inv * e1));
    } else {
      // (1 + P rho_m1) / r2 = (e1 + rho_m1) / (e1 r2).
      const QF mean_over_r2 = (e1 + c.f_ah_rho_m1) / (e1 * r2);
      if constexpr (A == AntennaPattern::kCone) {
        const FloatExponent<K / 2> y{base_hi + c.f_ah_g_nlos0.hi, base_lo + c.f_ah_g_nlos0.lo};
        return simd::Widen(Exp2Of(y) * mean_over_r2);
      } else {
        return simd::Widen(mean_over_r2 * c.f_ah_isotropic_power_mean);
      }
    }
  } else {
    const simd::LnSplit<F, K / 2> ln = simd::LnSplitFloat(r2);
    // base + A + B l as (large, small).
    auto gain = [&](const SplitF& a, const SplitF& b, float b_log2e) FWUAV_SIMD_LAMBDA_INLINE {
      return FloatExponent<K / 2>{(base_hi + a.hi) + ln.k * b.hi,
                                  ((base_lo + a.lo) + ln.k * b.lo) + ln.ln_z * b_log2e};
    };
    FloatExponent<K / 2> y_los, y_nlos;
    // UMa's losses are its fits; UMi's too when its UAV's height says so (UavTerms::umi_fits:
    // every UAV above ~10 m).
    if (M == ChannelModel::kUmaAv || u.umi_fits) {
      y_los = gain(c.f_a_los, u.f_b_los, u.f_b_los_log2e);
      y_nlos = gain(c.f_a_nlos, u.f_b_nlos, u.f_b_nlos_log2e);
    } else {
      // PL_LoS = max(FSPL, fit), PL_NLoS = max(PL_LoS, fit): minima of gains, compared on the
      // rounded sums (near a tie either pair is the same value to rounding). Free space: A - l.
      const FloatExponent<K / 2> fs{
          (base_hi + c.f_a_fs.hi) - ln.k,
          (base_lo + c.f_a_fs.lo) - ln.ln_z * std::numbers::log2e_v<float>};
      const FloatExponent<K / 2> fit_los = gain(c.f_a_los, u.f_b_los, u.f_b_los_log2e);
      const FloatExponent<K / 2> fit_nlos = gain(c.f_a_nlos, u.f_b_nlos, u.f_b_nlos_log2e);
      const auto fs_lower = (fs.large + fs.small) < (fit_los.large + fit_los.small);
      y_los = {simd::Select(fs_lower, fs.large, fit_los.large),
               simd::Select(fs_lower, fs.small, fit_los.small)};
      const auto los_lower = (y_los.large + y_los.small) < (fit_nlos.large + fit_nlos.small);
      y_nlos = {simd::Select(los_lower, y_los.large, fit_nlos.large),
                simd::Select(los_lower, y_los.small, fit_nlos.small)};
    }
    if (u.all_los) return simd::Widen(Exp2Of(y_los));
    const QF d = simd::Sqrt(d2f);
    const QF q = u.f_d1 / simd::Max(d, splat(u.f_d1));
    // (The rate's exponent clamped at -125: Exp2Float's range; 2^-125 is 0 to P's precision.)
    const QF p_los =
        simd::Fma(simd::Exp2Float(simd::Max(d * u.f_neg_rate, splat(-125.0f))), 1.0f - q, q);
    // The LoS/NLoS gap y_LoS - y_NLoS: the large parts' difference is exact; |gap| < ~45.
    const QF gap = (y_los.large - y_nlos.large) + (y_los.small - y_nlos.small);
    if constexpr (L == LosMode::kDbMean) {
      // y = y_NLoS + P gap: P gap joins the small part.
      const FloatExponent<K / 2> y{y_nlos.large, simd::Fma(p_los, gap, y_nlos.small)};
      return simd::Widen(Exp2Of(y));
    } else {
      // P 2^y_LoS + (1 - P) 2^y_NLoS = 2^y_NLoS (1 + P (2^gap - 1)).
      return simd::Widen(Exp2Of(y_nlos) *
                         simd::Fma(p_los, simd::Exp2Float(gap) - 1.0f, splat(1.0f)));
    }
  }
}

// LosMode::kSampled: one UAV's per-step terms of the draws, its cell and (3GPP) the shadowing's
// standard deviations, from the scalar functions of air_to_ground.h (so the same doubles as the
// reference SampledReceivedPowerW).
struct SampleTerms {
  ChannelCell cell;
  double sigma_los_db = 0.0, sigma_nlos_db = 0.0;
  SampleTerms() = default;
  SampleTerms(const ChannelParams& p, double x_m, double y_m, double height_m)
      : cell(CellOf(x_m, y_m, height_m, p.decorrelation_m)) {
    if (p.model == ChannelModel::kAlHourani) return;
    // The sigmas depend on the height only.
    const LinkLossDb link = p.model == ChannelModel::kUmaAv ? UmaAvLossDb(1.0, height_m, 2.0)
                                                            : UmiAvLossDb(1.0, height_m, 2.0);
    sigma_los_db = link.sigma_los_db;
    sigma_nlos_db = link.sigma_nlos_db;
  }
};

// Received powers [W] of the users j0.. of a group (d2 as in ModelPowersFloat) with each link's
// LoS state and shadowing drawn (DrawLink, channel_draws.h): P_LoS and the two gains are the
// formulas above in double, P with the full-precision Atan and Exp2 (so that it is within
// ~1e-15 of the scalar reference's, which decides the same u < P but for a u within that of P);
// the decision and the shadowing per lane in double; the power's Log2Short and Exp2Short
// (Log2Short 1.03e-9 absolute times B <= 2.3, Exp2Short 7.7e-9: within 2e-8 of the reference).
template <ChannelModel M, AntennaPattern A, std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<simd::F64N, K> SampledPowers(const ModelConstants& c,
                                                          const UavTerms& u, const SampleTerms& st,
                                                          std::uint64_t seed, std::size_t j0,
                                                          const simd::Pack<simd::F64N, K>& d2) {
  using Q = simd::Pack<simd::F64N, K>;
  const Q r2 = d2 + u.h2;  // d3D^2
  Q base = simd::Splat<simd::F64N, K>(c.log2_p), g_los, g_nlos, p_los;
  if constexpr (M == ChannelModel::kAlHourani) {
    const Q theta = simd::Atan(simd::Sqrt(d2) * u.inv_h);  // off the vertical [rad]
    if constexpr (A == AntennaPattern::kCone) {
      const Q x = theta * c.rad_to_scaled;
      base = c.log2_p -
             simd::Min(x * x * c.slope_db, simd::Splat<simd::F64N, K>(c.floor_db)) * kLog2PerDb;
    }
    const Q elevation_deg = 90.0 - theta * kDegPerRad;
    p_los = 1.0 / (simd::Exp2(c.ah_c0 - elevation_deg * c.ah_b) + 1.0);
    // Relative to the free-space 1 / d3D^2 (divided below).
    g_nlos = simd::Splat<simd::F64N, K>(c.ah_g_nlos0);
    g_los = g_nlos + c.ah_dlos;
  } else {
    const Q l = simd::Log2Short(r2);  // log2 d3D^2
    if constexpr (A == AntennaPattern::kCone) {
      base = simd::Splat<simd::F64N, K>(c.floor_base);
      if (simd::AnyLess(d2, u.cone_d2)) base = ConeBase<K>(c, u, d2);
    }
    if constexpr (M == ChannelModel::kUmaAv) {
      g_los = l * u.b_los + c.a_los;
      g_nlos = l * u.b_nlos + c.a_nlos;
    } else {
      g_los = simd::Min(c.a_fs - l, l * u.b_los + c.a_los);
      g_nlos = simd::Min(g_los, l * u.b_nlos + c.a_nlos);
    }
    if (u.all_los) {
      p_los = simd::Splat<simd::F64N, K>(1.0);
    } else {
      const Q d = simd::Sqrt(d2);
      const Q q = u.d1 / simd::Max(d, simd::Splat<simd::F64N, K>(u.d1));
      p_los = q + simd::Exp2(d * u.neg_rate) * (1.0 - q);
    }
  }
  constexpr std::size_t kN = Q::kLanes;
  constexpr bool kShadowing = M != ChannelModel::kAlHourani;
  alignas(64) double u_los[kN], z[kN];
  DrawLinks(seed, static_cast<std::uint32_t>(j0), kN, st.cell, kShadowing, u_los, z);
  // Per lane: LoS iff u < P (P in double, as the scalar reference decides it), then the state's
  // gain minus its shadowing, g - (sigma z) k.
  const auto los = simd::Load<simd::F64N, K>(u_los) < p_los;
  Q g = simd::Select(los, g_los, g_nlos);
  if constexpr (kShadowing) {
    const Q sigma = simd::Select(los, simd::Splat<simd::F64N, K>(st.sigma_los_db),
                                 simd::Splat<simd::F64N, K>(st.sigma_nlos_db));
    g = g - sigma * simd::Load<simd::F64N, K>(z) * kLog2PerDb;
  }
  const Q e = simd::Exp2Short(base + g);
  if constexpr (M == ChannelModel::kAlHourani) {
    return e / r2;
  } else {
    return e;
  }
}

// Calls f.template operator()<M, L, A>() for the selection of `p` (one switch per call).
template <typename F>
void DispatchModel(const ChannelParams& p, F&& f) {
  auto with_los = [&]<ChannelModel M>() {
    const bool cone = p.antenna == AntennaPattern::kCone;
    if (p.los == LosMode::kDbMean) {
      cone ? f.template operator()<M, LosMode::kDbMean, AntennaPattern::kCone>()
           : f.template operator()<M, LosMode::kDbMean, AntennaPattern::kIsotropic>();
    } else if (p.los == LosMode::kSampled) {
      cone ? f.template operator()<M, LosMode::kSampled, AntennaPattern::kCone>()
           : f.template operator()<M, LosMode::kSampled, AntennaPattern::kIsotropic>();
    } else {
      cone ? f.template operator()<M, LosMode::kPowerMean, AntennaPattern::kCone>()
           : f.template operator()<M, LosMode::kPowerMean, AntennaPattern::kIsotropic>();
    }
  };
  switch (p.model) {
    case ChannelModel::kAlHourani:
      with_los.template operator()<ChannelModel::kAlHourani>();
      break;
    case ChannelModel::kUmaAv:
      with_los.template operator()<ChannelModel::kUmaAv>();
      break;
    default:  // kUmiAv: ValidateChannelParams rejected everything else
      with_los.template operator()<ChannelModel::kUmiAv>();
      break;
  }
}

// The constants of `params`, kept per thread for the last parameters seen (as the paper
// kernel's, channel_kernel.cc); validated once per change.
const ModelConstants& ConstantsFor(const ChannelParams& params) {
  // (channel_params.h asserts that ChannelParams has no padding, so bytes equal = values equal.)
  thread_local ChannelParams cached_params;
  thread_local std::optional<ModelConstants> cached;
  if (!cached || std::memcmp(&cached_params, &params, sizeof params) != 0) {
    ValidateChannelParams(params);
    cached.emplace(params);
    cached_params = params;
  }
  return *cached;
}

template <std::size_t K>
FWUAV_SIMD_INLINE simd::Pack<simd::F64N, K> LoadUsersK(std::span<const double> v, std::size_t j,
                                                       std::size_t lanes, double pad) {
  return lanes == simd::Pack<simd::F64N, K>::kLanes
             ? simd::Load<simd::F64N, K>(&v[j])
             : simd::LoadPartial<K, simd::F64N>(&v[j], lanes, pad);
}
template <typename V, std::size_t K, typename E>
FWUAV_SIMD_INLINE void StoreUsersK(E* out, const simd::Pack<V, K>& v, std::size_t lanes) {
  if (lanes == K * (sizeof(V) / sizeof(E))) {  // a whole group
    simd::Store(out, v);
  } else {
    simd::StorePartial(out, v, lanes);
  }
}

// Users per group of the §11 kernels [native registers of doubles]: 4 for the sampled kernels
// (double precision), 8 for the single-precision mean kernels (4 registers of floats; measured
// on Zen 3: 1.2x the links per second of 4, which spent the time on the loop's dependency
// chains; software pipelining as in the paper's kernel, or the UAVs in the outer loop, were
// slower).
template <LosMode L>
constexpr std::size_t kModelGroupOf = L == LosMode::kSampled ? 4 : 8;

template <ChannelModel M, LosMode L, AntennaPattern A>
void ModelReceivedPowersW(const ModelConstants& c, const ChannelParams& params,
                          std::span<const double> user_x_m, std::span<const double> user_y_m,
                          double uav_x_m, double uav_y_m, double uav_height_m,
                          std::span<double> out_w) {
  constexpr std::size_t K = kModelGroupOf<L>;
  using Q = simd::Pack<simd::F64N, K>;
  const UavTerms u(M, c, uav_height_m);
  SampleTerms st;
  if constexpr (L == LosMode::kSampled) st = SampleTerms(params, uav_x_m, uav_y_m, uav_height_m);
  const std::size_t n = user_x_m.size();
  for (std::size_t j = 0; j < n; j += Q::kLanes) {
    const std::size_t lanes = std::min(Q::kLanes, n - j);
    const Q dx = LoadUsersK<K>(user_x_m, j, lanes, kPadM) - uav_x_m;
    const Q dy = LoadUsersK<K>(user_y_m, j, lanes, kPadM) - uav_y_m;
    if constexpr (L == LosMode::kSampled) {
      StoreUsersK(&out_w[j],
                  SampledPowers<M, A, K>(c, u, st, params.channel_seed, j, dx * dx + dy * dy),
                  lanes);
    } else {
      StoreUsersK(&out_w[j], ModelPowersFloat<M, L, A, K>(c, u, dx * dx + dy * dy), lanes);
    }
  }
}

// One step of a §11 model: users in groups of kModelGroupOf<L> native registers (outer loop), UAVs
// in the inner loop, as in the paper's ChannelStep, without its software pipelining. Out of line
// (one call per step), so that each instance shows in a profile.
template <ChannelModel M, LosMode L, AntennaPattern A>
__attribute__((noinline)) void ModelChannelStep(
    const ModelConstants& c, const ChannelParams& params, double timestep_s,
    std::span<const double> user_x_m, std::span<const double> user_y_m,
    std::span<const double> uav_x_m, std::span<const double> uav_y_m,
    std::span<const double> uav_height_m, LinkWorkspace& workspace) {
  constexpr std::size_t K = kModelGroupOf<L>;
  using Q = simd::Pack<simd::F64N, K>;
  using QI = simd::Pack<simd::I64N, K>;
  const std::size_t n = user_x_m.size();
  const std::size_t u = uav_x_m.size();
  // The per-UAV terms, once per step (the buffer grows once per thread, then is reused).
  thread_local std::vector<UavTerms> terms;
  if (terms.size() < u) terms.resize(u);
  for (std::size_t i = 0; i < u; ++i) terms[i] = UavTerms(M, c, uav_height_m[i]);
  thread_local std::vector<SampleTerms> samples;
  if constexpr (L == LosMode::kSampled) {
    if (samples.size() < u) samples.resize(u);
    for (std::size_t i = 0; i < u; ++i) {
      samples[i] = SampleTerms(params, uav_x_m[i], uav_y_m[i], uav_height_m[i]);
    }
  }
  const double noise = params.noise_power_w;
  const double bits_per_log2 = timestep_s * params.bandwidth_hz;
  for (std::size_t j = 0; j < n; j += Q::kLanes) {
    const std::size_t lanes = std::min(Q::kLanes, n - j);
    const Q x = LoadUsersK<K>(user_x_m, j, lanes, kPadM);
    const Q y = LoadUsersK<K>(user_y_m, j, lanes, kPadM);
    Q best = simd::Splat<simd::F64N, K>(-1.0), total = simd::Splat<simd::F64N, K>(0.0);
    QI serving = simd::Splat<simd::I64N, K>(0);
    for (std::size_t i = 0; i < u; ++i) {
      const Q dx = x - uav_x_m[i], dy = y - uav_y_m[i];
      Q s;
      if constexpr (L == LosMode::kSampled) {
        s = SampledPowers<M, A, K>(c, terms[i], samples[i], params.channel_seed, j,
                                   dx * dx + dy * dy);
      } else {
        s = ModelPowersFloat<M, L, A, K>(c, terms[i], dx * dx + dy * dy);
      }
      total = total + s;
      // Ties: the lower index stays. `auto`: a comparison's mask is I64N's Pack with GCC, another
      // 64-bit integer vector with Clang (Select takes either).
      const auto stronger = s > best;
      best = simd::Select(stronger, s, best);
      serving =
          simd::Select(stronger, simd::Splat<simd::I64N, K>(static_cast<std::int64_t>(i)), serving);
    }
    StoreUsersK(&workspace.best_w[j], best, lanes);
    StoreUsersK(&workspace.total_w[j], total, lanes);
    const Q rate = simd::Log2(best / ((total - best) + noise) + 1.0);
    StoreUsersK(&workspace.bits[j], rate * bits_per_log2, lanes);
    using I32N = simd::I32Of<simd::F64N>;
    simd::Pack<I32N, K> serving32;
    for (std::size_t v = 0; v < K; ++v) {
      serving32.v[v] = __builtin_convertvector(serving.v[v], I32N);
    }
    StoreUsersK(&workspace.serving[j], serving32, lanes);
  }
}

}  // namespace

void ModelReceivedPowersW(const ChannelParams& params, std::span<const double> user_x_m,
                          std::span<const double> user_y_m, double uav_x_m, double uav_y_m,
                          double uav_height_m, std::span<double> out_w) {
  const ModelConstants& c = ConstantsFor(params);
  DispatchModel(params, [&]<ChannelModel M, LosMode L, AntennaPattern A>() {
    ModelReceivedPowersW<M, L, A>(c, params, user_x_m, user_y_m, uav_x_m, uav_y_m, uav_height_m,
                                  out_w);
  });
}

void ModelChannelStep(const ChannelParams& params, double timestep_s,
                      std::span<const double> user_x_m, std::span<const double> user_y_m,
                      std::span<const double> uav_x_m, std::span<const double> uav_y_m,
                      std::span<const double> uav_height_m, LinkWorkspace& workspace) {
  const ModelConstants& c = ConstantsFor(params);
  DispatchModel(params, [&]<ChannelModel M, LosMode L, AntennaPattern A>() {
    ModelChannelStep<M, L, A>(c, params, timestep_s, user_x_m, user_y_m, uav_x_m, uav_y_m,
                              uav_height_m, workspace);
  });
}

}  // namespace fwuav::channel_kernel
