// The fast channel kernel (channel_kernel.cc, simd_math.h) against references:
//   - its math functions against long double libm (64-bit mantissa, ~1e-19 relative, so the
//     reference's own error is far below the bounds tested);
//   - its received powers and whole steps against the scalar libm reference ReceivedPowerW,
//     with default and non-default antenna patterns;
//   - whole episodes (100 random trials) against the scalar reference, to the 1e-6;
//   - fixed inputs against golden bit patterns, so that every build type (Debug -O0, Release
//     -O3, sanitizers, portable) must give the same bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include "model/antenna.h"
#include "model/channel.h"
#include "model/channel_test_util.h"
#include "model/energy.h"
#include "model/simd_math.h"

namespace fwuav {
namespace {

using V = simd::Pack<simd::F64, 1>;

// Applies a vector function to a list of inputs, eight at a time.
template <typename F>
std::vector<double> Map(const std::vector<double>& in, F f) {
  std::vector<double> out(in.size());
  for (std::size_t j = 0; j < in.size(); j += V::kLanes) {
    const std::size_t lanes = std::min(V::kLanes, in.size() - j);
    simd::StorePartial(&out[j], f(simd::LoadPartial<1>(&in[j], lanes, 1.0)), lanes);
  }
  return out;
}

std::vector<double> LogUniform(std::mt19937_64& rng, int count, double lo, double hi) {
  std::uniform_real_distribution<double> e(std::log(lo), std::log(hi));
  std::vector<double> v(count);
  for (double& x : v) x = std::exp(e(rng));
  return v;
}

// Bound of simd_math.h: |Log2(x) - log2 x| <= 1.72e-14 + 2u |log2 x|.
TEST(SimdMathTest, Log2WithinItsBound) {
  std::mt19937_64 rng(1);
  std::vector<double> x = LogUniform(rng, 200000, 1e-300, 1e300);
  const std::vector<double> near_one = LogUniform(rng, 200000, 0.5, 2.0);
  x.insert(x.end(), near_one.begin(), near_one.end());
  for (double v : {1.0, 2.0, 0.5, std::sqrt(0.5), std::sqrt(2.0), 1e4, 1e8, 0x1p-1022}) {
    x.push_back(v);
  }
  const std::vector<double> got = Map(x, [](const V& v) { return simd::Log2(v); });
  double worst = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const long double exact = std::log2(static_cast<long double>(x[j]));
    const double err = static_cast<double>(std::fabs(got[j] - exact));
    const double bound = 1.72e-14 + 2.3e-16 * std::fabs(static_cast<double>(exact));
    worst = std::max(worst, err / bound);
    ASSERT_LE(err, bound) << "x = " << x[j];
  }
  EXPECT_EQ(Map({1.0}, [](const V& v) { return simd::Log2(v); })[0], 0.0);  // padded rate lanes
  std::printf("Log2: worst error %.3f of the bound\n", worst);
}

// Bound of simd_math.h: relative error of Atan <= 4e-16.
TEST(SimdMathTest, AtanWithinItsBound) {
  std::mt19937_64 rng(3);
  std::vector<double> t = LogUniform(rng, 200000, 1e-8, 1e6);
  for (double v :
       {0.0, 0.66, 0.6600000000000001, 2.414213562373095, 2.4142135623730954, 1.0, 0.8}) {
    t.push_back(v);
  }
  const std::size_t positive = t.size();
  for (std::size_t j = 0; j < positive; j += 7) t.push_back(-t[j]);
  const std::vector<double> got = Map(t, [](const V& v) { return simd::Atan(v); });
  double worst = 0.0;
  for (std::size_t j = 0; j < t.size(); ++j) {
    if (t[j] == 0.0) {
      EXPECT_EQ(got[j], 0.0);
      continue;
    }
    const long double exact = std::atan(static_cast<long double>(t[j]));
    const double rel = static_cast<double>(std::fabs(got[j] / exact - 1.0L));
    worst = std::max(worst, rel);
    ASSERT_LE(rel, 4e-16) << "t = " << t[j];
  }
  std::printf("Atan: worst relative error %.3g\n", worst);
}

// Bound of simd_math.h: relative error of Exp2 <= 4u = 4.4e-16 on [-1022, 1023], saturating
// outside.
TEST(SimdMathTest, Exp2WithinItsBound) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-1022.0, 1023.0), narrow(-80.0, 10.0),
      half(-0.5, 0.5);
  std::vector<double> x;
  for (int j = 0; j < 200000; ++j) x.push_back(wide(rng));
  for (int j = 0; j < 200000; ++j) x.push_back(narrow(rng));
  for (int j = 0; j < 100000; ++j) x.push_back(std::round(narrow(rng)) + 0.5 + 1e-3 * half(rng));
  for (double v :
       {0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 0.4999999999999999, 1023.0, -1022.0, 1e-300, -37.25}) {
    x.push_back(v);
  }
  const std::vector<double> got = Map(x, [](const V& v) { return simd::Exp2(v); });
  double worst = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const long double exact = std::exp2(static_cast<long double>(x[j]));
    const double rel = static_cast<double>(std::fabs(got[j] / exact - 1.0L));
    worst = std::max(worst, rel);
    ASSERT_LE(rel, 4.0 * 0x1p-53) << "x = " << x[j];
  }
  EXPECT_EQ(Map({0.0}, [](const V& v) { return simd::Exp2(v); })[0], 1.0);
  EXPECT_EQ(Map({-5000.0}, [](const V& v) { return simd::Exp2(v); })[0], 0x1p-1022);
  EXPECT_TRUE(std::isfinite(Map({5000.0}, [](const V& v) { return simd::Exp2(v); })[0]));
  std::printf("Exp2: worst relative error %.3g (%.2f u)\n", worst, worst / 0x1p-53);
}

// The short variants of the §11 kernels, against long double at their stated bounds
// (simd_math.h): Exp2Short 7.7e-9 relative, Log2Short 1.03e-9 + 2u |log2 x| absolute.
TEST(SimdMathTest, ShortVariantsWithinTheirBounds) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> narrow(-200.0, 20.0), half(-0.5, 0.5);
  std::vector<double> x;
  for (int j = 0; j < 200000; ++j) x.push_back(narrow(rng));
  for (int j = 0; j < 50000; ++j) x.push_back(std::round(narrow(rng)) + 0.5 + 1e-3 * half(rng));
  for (double v : {0.0, 0.5, -0.5, 1023.0, -1022.0}) x.push_back(v);
  const std::vector<double> e = Map(x, [](const V& v) { return simd::Exp2Short(v); });
  double worst_exp = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double rel =
        static_cast<double>(std::fabs(e[j] / std::exp2(static_cast<long double>(x[j])) - 1.0L));
    worst_exp = std::max(worst_exp, rel);
    ASSERT_LE(rel, 7.7e-9) << "x = " << x[j];
  }
  EXPECT_EQ(Map({-5000.0}, [](const V& v) { return simd::Exp2Short(v); })[0], 0x1p-1022);

  std::vector<double> r = LogUniform(rng, 200000, 1e-2, 1e12);
  for (double v : {1.0, std::sqrt(0.5), std::sqrt(2.0), 4e8}) r.push_back(v);
  const std::vector<double> l = Map(r, [](const V& v) { return simd::Log2Short(v); });
  double worst_log = 0.0;
  for (std::size_t j = 0; j < r.size(); ++j) {
    const long double exact = std::log2(static_cast<long double>(r[j]));
    const double err = static_cast<double>(std::fabs(l[j] - exact));
    ASSERT_LE(err, 1.03e-9 + 2.3e-16 * std::fabs(static_cast<double>(exact))) << "x = " << r[j];
    worst_log = std::max(worst_log, err);
  }

  std::printf("Exp2Short: worst relative %.3g; Log2Short: worst %.3g\n", worst_exp, worst_log);
}

// AtanRatioFloat (the Al-Hourani mean kernels' angle, float lanes) against long double over the
// kernels' geometry, d in 0 .. 50 km and h in 20 .. 300 m as floats, and the reduction's
// boundaries (d = h tan(pi/12), d = h): within its stated ~3 u_f pi/2 = 2.8e-7 rad, and
// unbiased: the mean error is far below one float ulp of pi/2 (1.2e-7; a single-float pi/2
// alone would shift every angle by 4.4e-8).
TEST(SimdMathTest, AtanRatioFloatWithinItsBoundAndUnbiased) {
  constexpr std::size_t kLanes = sizeof(simd::F32) / sizeof(float);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> height(20.0, 300.0);
  const std::vector<double> dd = LogUniform(rng, 200000, 1e-3, 5e4);
  std::vector<float> d, h;
  for (double v : dd) {
    d.push_back(static_cast<float>(v));
    h.push_back(static_cast<float>(height(rng)));
  }
  for (float v : {0.0f, 100.0f, 26.794918f, 26.794920f, 1e9f}) {
    d.push_back(v);
    h.push_back(100.0f);
  }
  while (d.size() % kLanes != 0) d.push_back(1.0f), h.push_back(1.0f);
  double worst = 0.0, sum = 0.0;
  for (std::size_t j = 0; j < d.size(); j += kLanes) {
    float out[kLanes];
    simd::Store(out, simd::AtanRatioFloat(simd::Load<simd::F32, 1>(&d[j]),
                                          simd::Load<simd::F32, 1>(&h[j])));
    for (std::size_t k = 0; k < kLanes; ++k) {
      const long double exact =
          std::atan2(static_cast<long double>(d[j + k]), static_cast<long double>(h[j + k]));
      const double err = static_cast<double>(out[k] - exact);
      worst = std::max(worst, std::fabs(err));
      sum += err;
      ASSERT_LE(std::fabs(err), 2.8e-7) << "d = " << d[j + k] << " h = " << h[j + k];
    }
  }
  const double mean = sum / static_cast<double>(d.size());
  EXPECT_LE(std::fabs(mean), 1e-8);
  EXPECT_EQ(simd::AtanRatioFloat(simd::Splat<simd::F32, 1>(0.0f), simd::Splat<simd::F32, 1>(1.0f))
                .v[0][0],
            0.0f);
  std::printf("AtanRatioFloat: worst %.3g rad, mean error %+.3g rad\n", worst, mean);
}

// The kernel's d^2 threshold of the antenna floor: theta* = eta sqrt(floor/slope), so with the
// defaults theta* = 30 sqrt(20/12) = 38.73 deg and the floor starts at d = tan(theta*) h =
// 0.8018 h. Links on either side must match the reference, whatever the pattern.
struct Pattern {
  double beamwidth_deg, slope_db, floor_db;
};
constexpr std::array<Pattern, 7> kPatterns{{
    {30.0, 12.0, 20.0},  // the paper's: theta* = 38.7 deg
    {60.0, 12.0, 20.0},  // theta* = 77.5 deg, a wide cone
    {10.0, 3.0, 30.0},   // theta* = 31.6 deg
    {30.0, 12.0, 60.0},  // theta* = 67.1 deg
    {30.0, 3.0, 60.0},   // theta* = 134 deg >= 90: never at the floor, every link needs its angle
    {30.0, 0.0, 20.0},   // flat pattern: gain 0 dB everywhere
    {30.0, 12.0, 0.0},   // floor 0 dB: gain 0 dB everywhere, no angle needed
}};

ChannelParams WithPattern(const Pattern& pattern) {
  ChannelParams p;
  p.beamwidth_deg = pattern.beamwidth_deg;
  p.gain_slope_db = pattern.slope_db;
  p.gain_floor_db = pattern.floor_db;
  return p;
}

// The kernel's error bound per link (channel_kernel.cc: single-precision logarithm and
// exponential, 6.2e-7 relative) and per rate (twice that, through the SINR).
constexpr double kPowerBound = 6.2e-7;
constexpr double kRateBound = 2.0 * kPowerBound;

// Received powers against the scalar reference, with distances spread around the threshold,
// to the kernel's bound (the reference's own rounding, ~1e-15, is negligible beside it).
TEST(ChannelKernelTest, ReceivedPowersMatchScalarReferenceForEveryPattern) {
  for (const Pattern& pattern : kPatterns) {
    const ChannelParams p = WithPattern(pattern);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> height(20.0, 300.0), ratio(0.0, 3.0), dir(0.0, 6.3);
    std::uniform_int_distribution<int> count(1, 40);
    for (int trial = 0; trial < 200; ++trial) {
      const double h = height(rng);
      const int n = count(rng);  // 1..40: every tail length
      std::vector<double> ux(n), uy(n), d(n), out(n);
      for (int j = 0; j < n; ++j) {
        // d/h in [0, 3] and a few exactly at tan(theta*) +- 1 ulp.
        double q = ratio(rng);
        if (j % 9 == 0) q = 0.80178372573727319;
        const double a = dir(rng);
        ux[j] = 500.0 + q * h * std::cos(a);
        uy[j] = -200.0 + q * h * std::sin(a);
        d[j] = std::hypot(ux[j] - 500.0, uy[j] + 200.0);
      }
      ReceivedPowersW(p, ux, uy, 500.0, -200.0, h, out);
      for (int j = 0; j < n; ++j) {
        const double ref = ReceivedPowerW(d[j], h, p);
        ASSERT_NEAR(out[j] / ref, 1.0, kPowerBound)
            << "eta " << pattern.beamwidth_deg << " slope " << pattern.slope_db << " floor "
            << pattern.floor_db << " d " << d[j] << " h " << h;
      }
    }
  }
}

// Whole steps for every pattern against the scalar association and rate.
TEST(ChannelKernelTest, StepMatchesScalarReferenceForEveryPattern) {
  const testing::Layout l = testing::RandomLayout(12, 203, 7, 2000.0);
  for (const Pattern& pattern : kPatterns) {
    const ChannelParams p = WithPattern(pattern);
    LinkWorkspace ws;
    std::vector<double> bits(7);
    std::vector<std::int32_t> served(7);
    ChannelStep(p, 2.0, l.ux, l.uy, l.vx, l.vy, l.vh, ws, bits, served);
    const testing::ReferenceStep expected = testing::ScalarStep(p, 2.0, l);
    for (int j = 0; j < 203; ++j) ASSERT_EQ(ws.serving[j], expected.serving[j]) << "user " << j;
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(bits[i], expected.bits[i], kRateBound * expected.bits[i]) << "uav " << i;
    }
  }
}

// The oracle's path (ReceivedPowersW + StepBitsWithCandidate) against the scalar step.
TEST(ChannelKernelTest, CandidateBitsMatchScalarReference) {
  const ChannelParams p;
  std::mt19937_64 rng(13);
  for (int n : {1, 7, 8, 9, 100, 333}) {
    const auto [got, expected] = testing::CandidateBits(p, rng, n);
    EXPECT_NEAR(got / expected, 1.0, kRateBound) << "users " << n;
  }
}

// The acceptance bound: per-episode throughput and EE of the fast kernel within 1e-6
// relative of the scalar double-precision reference over 100 random trials, U = 1..20, heights
// 20-300 m. The per-link errors are unbiased (next test) and average out over the ~10^5 links
// of an episode: 1.9e-9 is the worst seen here, so 2e-8 is asserted too, to catch a bias.
TEST(ChannelKernelTest, EpisodeThroughputAndEeMatchScalarReference) {
  std::mt19937_64 rng(2026);
  std::uniform_int_distribution<int> fleet(1, 20);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const int uavs = trial < 20 ? trial + 1 : fleet(rng);
    const testing::EpisodePair e = testing::RunEpisodePair(ChannelParams{}, rng, uavs, 25);
    const double rel_bits = std::fabs(e.fast_bits / e.ref_bits - 1.0);
    const double rel_ee = std::fabs(e.fast_ee / e.ref_ee - 1.0);
    EXPECT_LE(rel_bits, 1e-6) << "trial " << trial << ", U = " << uavs;
    EXPECT_LE(rel_ee, 1e-6) << "trial " << trial << ", U = " << uavs;
    EXPECT_LE(rel_bits, 2e-8) << "trial " << trial << ", U = " << uavs;
    worst = std::max({worst, rel_bits, rel_ee});
  }
  std::printf("episodes: worst relative difference %.3g\n", worst);
}

// The per-link errors against a long double evaluation of model.md eq. 2: within the bound, and
// unbiased (|mean| << rms), which is what lets them average out over an episode. Measured: max
// 2.7e-7, rms 5.6e-8, mean -1.2e-9 over 5.1 M links; asserted on 300 k: |mean| <= 1e-8.
TEST(ChannelKernelTest, PowerErrorsAreBoundedAndUnbiased) {
  const ChannelParams p;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> height(20.0, 300.0), log_d(std::log(0.01), std::log(5e4)),
      dir(0.0, 2.0 * std::numbers::pi);
  double worst = 0.0, sum = 0.0, sum2 = 0.0;
  int count = 0;
  for (int trial = 0; trial < 1200; ++trial) {
    const double h = height(rng);
    const int n = 250;
    std::vector<double> ux(n), uy(n), out(n);
    for (int j = 0; j < n; ++j) {
      const double d = std::exp(log_d(rng)), a = dir(rng);
      ux[j] = d * std::cos(a), uy[j] = d * std::sin(a);
    }
    ReceivedPowersW(p, ux, uy, 0.0, 0.0, h, out);
    for (int j = 0; j < n; ++j) {
      const long double d = std::hypot(static_cast<long double>(ux[j]), uy[j]), hl = h;
      const long double theta_deg = std::atan(d / hl) * (180.0L / std::numbers::pi_v<long double>);
      const long double x = theta_deg / p.beamwidth_deg;
      const long double gain_db = -std::min<long double>(p.gain_floor_db, p.gain_slope_db * x * x);
      const long double ref = p.tx_power_w *
                              std::pow(10.0L, (p.near_field_loss_db + gain_db) / 10) *
                              std::pow(d * d + hl * hl, -p.pathloss_exponent / 2.0L);
      const double rel = static_cast<double>(out[j] / ref - 1.0L);
      worst = std::max(worst, std::fabs(rel));
      sum += rel, sum2 += rel * rel, ++count;
    }
  }
  const double mean = sum / count, rms = std::sqrt(sum2 / count);
  std::printf("links %d: worst %.3g, rms %.3g, mean %.3g\n", count, worst, rms, mean);
  EXPECT_LE(worst, kPowerBound);
  EXPECT_LE(std::fabs(mean), 1e-8);
}

// Golden bit patterns of the kernel on fixed inputs: every build type must reproduce them.
// To regenerate after an intended change of the kernel's arithmetic, run
//   cd build/release/src/model
//   FWUAV_PRINT_GOLDEN=1 ./model_channel_kernel_test --gtest_filter='*Golden*'
// and paste the printed arrays below (then check a Debug build agrees).
struct GoldenOutputs {
  std::vector<double> powers, step_bits, user_bits, candidate;
};

GoldenOutputs ComputeGoldenOutputs() {
  ChannelParams p;
  // 13 users (one full group of 8 and a tail of 5): under a UAV, inside and outside its cone.
  const std::vector<double> ux{0.0,   30.0,   -75.0,  79.9,   80.3,   400.0, 1000.0,
                               999.0, 1050.0, 2500.0, -300.0, 1200.5, 10.0};
  const std::vector<double> uy{0.0,  -10.0, 20.0,  0.0,   0.0,   -400.0, 0.0,
                               30.0, 0.0,   100.0, 250.0, 900.0, 3000.0};
  const std::vector<double> vx{0.0, 1000.0, 1500.0}, vy{0.0, 0.0, 900.0}, vh{100.0, 37.5, 290.0};
  GoldenOutputs g;
  g.powers.resize(ux.size());
  ReceivedPowersW(p, ux, uy, vx[0], vy[0], vh[0], g.powers);
  LinkWorkspace ws;
  g.step_bits.resize(vx.size());
  std::vector<std::int32_t> served(vx.size());
  ChannelStep(p, 2.0, ux, uy, vx, vy, vh, ws, g.step_bits, served);
  g.user_bits.assign(ws.bits.begin(), ws.bits.begin() + ux.size());
  std::vector<double> others(ux.size()), total(ux.size(), 0.0), best(ux.size(), 0.0);
  for (int i = 1; i < 3; ++i) {
    ReceivedPowersW(p, ux, uy, vx[i], vy[i], vh[i], others);
    for (std::size_t j = 0; j < ux.size(); ++j) {
      total[j] += others[j];
      best[j] = std::max(best[j], others[j]);
    }
  }
  g.candidate = {StepBitsWithCandidate(p, 2.0, g.powers, total, best)};
  // The pattern with no floor (every lane through Atan).
  p.gain_slope_db = 3.0;
  p.gain_floor_db = 60.0;
  std::vector<double> wide(ux.size());
  ReceivedPowersW(p, ux, uy, vx[1], vy[1], vh[1], wide);
  g.powers.insert(g.powers.end(), wide.begin(), wide.end());
  return g;
}

void ExpectBits(const char* name, const std::vector<double>& got,
                const std::vector<std::uint64_t>& golden) {
  if (std::getenv("FWUAV_PRINT_GOLDEN") != nullptr) {
    std::printf("  const std::vector<std::uint64_t> %s{\n", name);
    for (double v : got)
      std::printf("      0x%016llxULL,\n", (unsigned long long)std::bit_cast<std::uint64_t>(v));
    std::printf("  };\n");
    return;
  }
  ASSERT_EQ(got.size(), golden.size()) << name;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got[k]), golden[k])
        << name << "[" << k << "] = " << got[k] << " vs golden "
        << std::bit_cast<double>(golden[k]);
  }
}

TEST(ChannelKernelTest, GoldenBitPatterns) {
  const GoldenOutputs g = ComputeGoldenOutputs();
  const std::vector<std::uint64_t> kPowers{
      0x3e4395d520000000ULL, 0x3e2b89ba40000000ULL, 0x3dd2ed3880000000ULL, 0x3dce9c0780000000ULL,
      0x3dcdbbd200000000ULL, 0x3d84690be0000000ULL, 0x3d69395200000000ULL, 0x3d6940b4c0000000ULL,
      0x3d66ca1ca0000000ULL, 0x3d3dab5e40000000ULL, 0x3d9578b8e0000000ULL, 0x3d55a4b080000000ULL,
      0x3d34468da0000000ULL, 0x3d4b3b8200000000ULL, 0x3d4d4922e0000000ULL, 0x3d46ec2880000000ULL,
      0x3d50a03e80000000ULL, 0x3d50a4b520000000ULL, 0x3d5e3323e0000000ULL, 0x3e733406a0000000ULL,
      0x3e4cfaaec0000000ULL, 0x3e28152e60000000ULL, 0x3d35023400000000ULL, 0x3d3c2a4240000000ULL,
      0x3d508a7080000000ULL, 0x3d0feacf20000000ULL,
  };
  const std::vector<std::uint64_t> kStepBits{
      0x41d8c288d4e8be33ULL,
      0x41d19a74996e3038ULL,
      0x4195db4d3d847f39ULL,
  };
  const std::vector<std::uint64_t> kUserBits{
      0x41bd75093dc7b6a5ULL, 0x41b9c260ee59f34eULL, 0x41a9ee65910aff90ULL, 0x41a77a0dded087f6ULL,
      0x41a747d8dc300823ULL, 0x418240c63f476995ULL, 0x41c1e93cd71e79ebULL, 0x41b2343d1dfde259ULL,
      0x41b0631b997deab1ULL, 0x416ff9d52e88595eULL, 0x4194c9e8e64a673cULL, 0x41907d474262976eULL,
      0x4155ecb5550dc9f4ULL,
  };
  const std::vector<std::uint64_t> kCandidate{
      0x41e5dd5921179b2fULL,
  };
  ExpectBits("kPowers", g.powers, kPowers);
  ExpectBits("kStepBits", g.step_bits, kStepBits);
  ExpectBits("kUserBits", g.user_bits, kUserBits);
  ExpectBits("kCandidate", g.candidate, kCandidate);
}

}  // namespace
}  // namespace fwuav
