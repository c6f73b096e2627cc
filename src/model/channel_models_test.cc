// The channel models of model.md §11 (al-hourani, 3gpp-uma-av, 3gpp-umi-av) and the antenna
// selection, through the channel's entry points (channel.h):
//   - the scalar reference ReceivedPowerW against the §11 check values;
//   - the vectorised kernel (ReceivedPowersW, ChannelStep, StepBitsWithCandidate) against the
//     scalar reference per link, per step and per episode, for every model x LoS mode x antenna;
//   - golden hashes of the kernel's bits on fixed inputs, so that Debug and Release (and every
//     other build type) must agree for the new models as for the paper's;
//   - the selections that are rejected (LosMode::kSampled).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "model/air_to_ground.h"
#include "model/antenna.h"
#include "model/channel.h"
#include "model/channel_test_util.h"
#include "model/energy.h"
#include "util/errors.h"

namespace fwuav {
namespace {

// One selection of the channel: model (and environment), LoS mode, antenna.
struct Variant {
  ChannelModel model;
  AlHouraniEnvironment environment;
  LosMode los;
  AntennaPattern antenna;
};

std::string Name(const Variant& v) {
  static const char* const kEnvironments[] = {"suburban", "urban", "dense-urban", "highrise-urban"};
  std::string s;
  switch (v.model) {
    case ChannelModel::kPaper:
      s = "paper";
      break;
    case ChannelModel::kAlHourani:
      s = std::string("al-hourani ") + kEnvironments[static_cast<int>(v.environment) & 3];
      break;
    case ChannelModel::kUmaAv:
      s = "3gpp-uma-av";
      break;
    case ChannelModel::kUmiAv:
      s = "3gpp-umi-av";
      break;
  }
  s += v.los == LosMode::kDbMean ? " db-mean" : " power-mean";
  s += v.antenna == AntennaPattern::kCone ? " cone" : " isotropic";
  return s;
}

ChannelParams ParamsOf(const Variant& v) {
  ChannelParams p;
  p.model = v.model;
  p.environment = v.environment;
  p.los = v.los;
  p.antenna = v.antenna;
  return p;
}

// Every §11 model (Al-Hourani in all four environments) x LoS mode x antenna: 24 variants.
std::vector<Variant> AllVariants() {
  std::vector<Variant> out;
  const std::vector<std::pair<ChannelModel, AlHouraniEnvironment>> models{
      {ChannelModel::kAlHourani, AlHouraniEnvironment::kSuburban},
      {ChannelModel::kAlHourani, AlHouraniEnvironment::kUrban},
      {ChannelModel::kAlHourani, AlHouraniEnvironment::kDenseUrban},
      {ChannelModel::kAlHourani, AlHouraniEnvironment::kHighriseUrban},
      {ChannelModel::kUmaAv, AlHouraniEnvironment::kUrban},
      {ChannelModel::kUmiAv, AlHouraniEnvironment::kUrban},
  };
  for (const auto& [m, e] : models) {
    for (LosMode los : {LosMode::kDbMean, LosMode::kPowerMean}) {
      for (AntennaPattern a : {AntennaPattern::kCone, AntennaPattern::kIsotropic}) {
        out.push_back({m, e, los, a});
      }
    }
  }
  return out;
}

// The kernel's bound per link for the §11 db-mean and power-mean models (channel_model_kernel.cc,
// ModelPowersFloat: single precision with the exponents' large parts exact; the largest term is
// P_LoS's float error times the LoS/NLoS gap in the exponent, for Al-Hourani's steep suburban
// P(theta) up to ~2e-6; measured 2.34e-6, mean error within 3.2e-8 per variant) and per rate
// (twice that, through the SINR).
constexpr double kModelPowerBound = 4e-6;
constexpr double kModelRateBound = 2.0 * kModelPowerBound;
// The paper kernel's bound (single precision per link), for the paper model's isotropic antenna.
constexpr double kPaperPowerBound = 6.2e-7;

// model.md §11's check values: with p = 1 W and the isotropic antenna, S = 10^(-PL/10), so
// -10 log10 S is the table's db-mean or power-mean loss; the cone multiplies S by mu(theta).
TEST(ChannelModelsTest, ScalarReferenceGivesTheCheckValues) {
  struct Row {
    ChannelModel model;
    AlHouraniEnvironment environment;
    double h_m, d_m, db_mean_db, power_mean_db;
  };
  using E = AlHouraniEnvironment;
  const Row rows[] = {
      {ChannelModel::kAlHourani, E::kUrban, 100, 100, 83.092537, 82.619487},
      {ChannelModel::kAlHourani, E::kUrban, 50, 500, 111.487522, 105.379347},
      {ChannelModel::kAlHourani, E::kDenseUrban, 100, 100, 88.305118, 84.284608},
      {ChannelModel::kAlHourani, E::kHighriseUrban, 20, 1000, 132.326314, 123.602167},
      {ChannelModel::kUmaAv, E::kUrban, 50, 500, 95.631003, 93.951791},
      {ChannelModel::kUmaAv, E::kUrban, 20, 1000, 111.760469, 102.126123},
      {ChannelModel::kUmiAv, E::kUrban, 50, 500, 110.566914, 98.920539},
      {ChannelModel::kUmiAv, E::kUrban, 200, 300, 91.939039, 91.217237},
  };
  for (const Row& r : rows) {
    for (LosMode los : {LosMode::kDbMean, LosMode::kPowerMean}) {
      const Variant v{r.model, r.environment, los, AntennaPattern::kIsotropic};
      SCOPED_TRACE(Name(v) + " h " + std::to_string(r.h_m) + " d " + std::to_string(r.d_m));
      const ChannelParams p = ParamsOf(v);
      const double s = ReceivedPowerW(r.d_m, r.h_m, p);
      EXPECT_NEAR(-10.0 * std::log10(s), los == LosMode::kDbMean ? r.db_mean_db : r.power_mean_db,
                  1e-6);
      ChannelParams cone = p;
      cone.antenna = AntennaPattern::kCone;
      const double mu = LinearFromDb(AntennaGainDb(OffVerticalAngleDeg(r.d_m, r.h_m), cone));
      EXPECT_NEAR(ReceivedPowerW(r.d_m, r.h_m, cone) / (s * mu), 1.0, 1e-14);
      ChannelParams watts = p;
      watts.tx_power_w = 0.25;
      EXPECT_NEAR(ReceivedPowerW(r.d_m, r.h_m, watts) / s, 0.25, 1e-15);
    }
  }
  // The carrier moves only the free-space part: Al-Hourani's loss at 4 GHz is 6.0206 dB more.
  ChannelParams p4 =
      ParamsOf({ChannelModel::kAlHourani, E::kUrban, LosMode::kDbMean, AntennaPattern::kIsotropic});
  const double s2 = ReceivedPowerW(100.0, 100.0, p4);
  p4.carrier_ghz = 4.0;
  EXPECT_NEAR(10.0 * std::log10(s2 / ReceivedPowerW(100.0, 100.0, p4)), 20.0 * std::log10(2.0),
              1e-9);
  // The paper model never reads f_c, environment or los; its isotropic antenna drops mu.
  ChannelParams paper;
  const double paper_s = ReceivedPowerW(50.0, 100.0, paper);
  paper.carrier_ghz = 5.0;
  paper.los = LosMode::kPowerMean;
  paper.environment = E::kHighriseUrban;
  EXPECT_EQ(ReceivedPowerW(50.0, 100.0, paper), paper_s);
  paper.antenna = AntennaPattern::kIsotropic;
  EXPECT_NEAR(ReceivedPowerW(50.0, 100.0, paper) / (1.445440e-4 * std::pow(12500.0, -1.05)), 1.0,
              1e-6);
}

TEST(ChannelModelsTest, SampledLosModeNeedsItsKeyAndACell) {
  ChannelParams p;
  p.los = LosMode::kSampled;
  EXPECT_NO_THROW(ValidateChannelParams(p));  // the paper model ignores `los`
  for (ChannelModel m : {ChannelModel::kAlHourani, ChannelModel::kUmaAv, ChannelModel::kUmiAv}) {
    p.model = m;
    EXPECT_NO_THROW(ValidateChannelParams(p));
    // The scalar reference without the link's key cannot sample (SampledReceivedPowerW can).
    EXPECT_THROW(ReceivedPowerW(10.0, 100.0, p), InputError);
    p.decorrelation_m = 0.0;
    EXPECT_THROW(ValidateChannelParams(p), InputError);
    std::vector<double> x{0.0}, y{0.0}, out(1);
    EXPECT_THROW(ReceivedPowersW(p, x, y, 0.0, 0.0, 100.0, out), InputError);
    p.decorrelation_m = 50.0;
  }
  p.los = LosMode::kDbMean;
  p.carrier_ghz = 0.0;
  EXPECT_THROW(ValidateChannelParams(p), InputError);
  p.carrier_ghz = 2.0;
  EXPECT_NO_THROW(ValidateChannelParams(p));
  p.model = static_cast<ChannelModel>(7);
  EXPECT_THROW(ValidateChannelParams(p), InputError);
}

// Received powers per link against the scalar reference: heights 20-300 m (across the 3GPP
// clamp at 22.5 m and UMa's 100 m) and 5 m (below ~10 m UMi's free-space loss is PL_LoS's max
// near the UAV: the kernel's general path, UavTerms::umi_fits false), d/h from 0 to 3 (the
// cone's edge at 0.80 h) and beyond, every tail length.
TEST(ChannelModelsTest, ReceivedPowersMatchScalarReference) {
  double worst_all = 0.0;
  for (const Variant& v : AllVariants()) {
    const ChannelParams p = ParamsOf(v);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> height(20.0, 300.0), ratio(0.0, 3.0), dir(0.0, 6.3),
        log_far(std::log(300.0), std::log(2e4));
    std::uniform_int_distribution<int> count(1, 40);
    double worst = 0.0, sum = 0.0, sum2 = 0.0;
    int links = 0;
    for (int trial = 0; trial < 300; ++trial) {
      double h = trial % 50 == 0 ? 22.5 : trial % 50 == 1 ? 100.0 : height(rng);
      if (trial % 25 == 2) h = 5.0;  // (after the draw: the other layouts stay as they were)
      const int n = count(rng);
      std::vector<double> ux(n), uy(n), d(n), out(n);
      for (int j = 0; j < n; ++j) {
        const double q = j % 7 == 0 ? 0.80178372573727319 : ratio(rng);
        const double r = j % 3 == 0 ? std::exp(log_far(rng)) : q * h;
        const double a = dir(rng);
        ux[j] = 300.0 + r * std::cos(a);
        uy[j] = -700.0 + r * std::sin(a);
        d[j] = std::hypot(ux[j] - 300.0, uy[j] + 700.0);
      }
      ReceivedPowersW(p, ux, uy, 300.0, -700.0, h, out);
      for (int j = 0; j < n; ++j) {
        const double ref = ReceivedPowerW(d[j], h, p);
        const double signed_rel = out[j] / ref - 1.0;
        const double rel = std::fabs(signed_rel);
        worst = std::max(worst, rel);
        sum += signed_rel;
        sum2 += signed_rel * signed_rel;
        ++links;
        ASSERT_LE(rel, kModelPowerBound) << Name(v) << " d " << d[j] << " h " << h;
      }
    }
    std::printf("  %-40s worst %.3g  mean %+.3g  rms %.3g  (%d links)\n", Name(v).c_str(), worst,
                sum / links, std::sqrt(sum2 / links), links);
    worst_all = std::max(worst_all, worst);
  }
  std::printf("model powers: worst relative difference %.3g\n", worst_all);
}

// The paper model with the isotropic antenna goes through the paper kernel (floor 0 dB).
TEST(ChannelModelsTest, PaperIsotropicMatchesScalarReference) {
  ChannelParams p;
  p.antenna = AntennaPattern::kIsotropic;
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> pos(-2000.0, 2000.0);
  std::vector<double> ux(333), uy(333), out(333);
  for (int j = 0; j < 333; ++j) ux[j] = pos(rng), uy[j] = pos(rng);
  ReceivedPowersW(p, ux, uy, 10.0, 20.0, 80.0, out);
  for (int j = 0; j < 333; ++j) {
    const double d = std::hypot(ux[j] - 10.0, uy[j] - 20.0);
    const double ref = 1.445440e-4 * std::pow(d * d + 6400.0, -1.05);
    ASSERT_NEAR(out[j] / ReceivedPowerW(d, 80.0, p), 1.0, kPaperPowerBound) << "d " << d;
    ASSERT_NEAR(ReceivedPowerW(d, 80.0, p) / ref, 1.0, 1e-6);  // c = -38.4 dB is 1.44544e-4
  }
}

// Whole steps against the scalar association and rate, for every variant.
TEST(ChannelModelsTest, StepMatchesScalarReference) {
  const testing::Layout l = testing::RandomLayout(21, 203, 7, 2000.0);
  for (const Variant& v : AllVariants()) {
    const ChannelParams p = ParamsOf(v);
    LinkWorkspace ws;
    std::vector<double> bits(7);
    std::vector<std::int32_t> served(7);
    ChannelStep(p, 2.0, l.ux, l.uy, l.vx, l.vy, l.vh, ws, bits, served);
    const testing::ReferenceStep expected = testing::ScalarStep(p, 2.0, l);
    for (int j = 0; j < 203; ++j) {
      ASSERT_EQ(ws.serving[j], expected.serving[j]) << Name(v) << " user " << j;
    }
    for (int i = 0; i < 7; ++i) {
      EXPECT_EQ(served[i], expected.served[i]) << Name(v) << " uav " << i;
      EXPECT_NEAR(bits[i], expected.bits[i], kModelRateBound * expected.bits[i] + 1e-6)
          << Name(v) << " uav " << i;
    }
  }
}

// The oracle's path (ReceivedPowersW + StepBitsWithCandidate) against the scalar step.
TEST(ChannelModelsTest, CandidateBitsMatchScalarReference) {
  for (const Variant& v : AllVariants()) {
    const ChannelParams p = ParamsOf(v);
    std::mt19937_64 rng(23);
    for (int n : {1, 9, 100, 333}) {
      const auto [got, expected] = testing::CandidateBits(p, rng, n);
      EXPECT_NEAR(got / expected, 1.0, kModelRateBound) << Name(v) << " users " << n;
    }
  }
}

// Every model x LoS mode, 100 random trials each (U = 1..20), the antenna alternating between
// trials (50 trials per model x LoS mode x antenna) and Al-Hourani's environment cycling. The
// scalar reference costs most of the time, so the episodes are 2 steps long.
TEST(ChannelModelsTest, EpisodeThroughputAndEeMatchScalarReference) {
  double worst = 0.0;
  for (ChannelModel m : {ChannelModel::kAlHourani, ChannelModel::kUmaAv, ChannelModel::kUmiAv}) {
    for (LosMode los : {LosMode::kDbMean, LosMode::kPowerMean}) {
      std::mt19937_64 rng(2027);
      std::uniform_int_distribution<int> fleet(1, 20);
      for (int trial = 0; trial < 100; ++trial) {
        const Variant v{m, AlHouraniEnvironment((trial / 2) % 4), los,
                        trial % 2 == 0 ? AntennaPattern::kCone : AntennaPattern::kIsotropic};
        const int uavs = trial < 20 ? trial + 1 : fleet(rng);
        const testing::EpisodePair e = testing::RunEpisodePair(ParamsOf(v), rng, uavs, 2);
        const double rel_bits = std::fabs(e.fast_bits / e.ref_bits - 1.0);
        const double rel_ee = std::fabs(e.fast_ee / e.ref_ee - 1.0);
        EXPECT_LE(rel_bits, 1e-6) << Name(v) << " trial " << trial << ", U = " << uavs;
        EXPECT_LE(rel_ee, 1e-6) << Name(v) << " trial " << trial << ", U = " << uavs;
        worst = std::max({worst, rel_bits, rel_ee});
      }
    }
  }
  std::printf("model episodes: worst relative difference %.3g\n", worst);
}

// Golden hashes of the kernel's bits on fixed inputs (the paper golden test's layout), one per
// variant: every build type must reproduce them. To regenerate after an intended change of the
// kernel's arithmetic, run
//   cd build/release/src/model
//   FWUAV_PRINT_GOLDEN=1 ./model_channel_models_test --gtest_filter='*Golden*'
// paste the printed table below, and check that a Debug build agrees.
std::uint64_t GoldenHash(const ChannelParams& p) {
  const std::vector<double> ux{0.0,    30.0,   -75.0,  79.9, 80.3, 400.0, 1000.0, 999.0, 1050.0,
                               2500.0, -300.0, 1200.5, 10.0, 5.0,  -17.0, 250.0,  3.0,   -90.0};
  const std::vector<double> uy{0.0,   -10.0, 20.0,  0.0,    0.0,  -400.0, 0.0,   30.0, 0.0,
                               100.0, 250.0, 900.0, 3000.0, 12.0, 40.0,   -60.0, 1.0,  5.0};
  const std::vector<double> vx{0.0, 1000.0, 1500.0}, vy{0.0, 0.0, 900.0}, vh{100.0, 21.0, 290.0};
  std::vector<double> values;
  for (std::size_t i = 0; i < vx.size(); ++i) {
    std::vector<double> s(ux.size());
    ReceivedPowersW(p, ux, uy, vx[i], vy[i], vh[i], s);
    values.insert(values.end(), s.begin(), s.end());
  }
  LinkWorkspace ws;
  std::vector<double> bits(vx.size());
  std::vector<std::int32_t> served(vx.size());
  ChannelStep(p, 2.0, ux, uy, vx, vy, vh, ws, bits, served);
  values.insert(values.end(), bits.begin(), bits.end());
  values.insert(values.end(), ws.bits.begin(), ws.bits.begin() + ux.size());
  std::uint64_t hash = 1469598103934665603ULL;  // FNV-1a over the bit patterns
  for (double v : values) {
    const std::uint64_t b = std::bit_cast<std::uint64_t>(v);
    for (int k = 0; k < 8; ++k) {
      hash ^= (b >> (8 * k)) & 0xff;
      hash *= 1099511628211ULL;
    }
  }
  return hash;
}

TEST(ChannelModelsTest, GoldenBitHashes) {
  const std::vector<std::uint64_t> kGolden{
      0xc6ef448f2d345038ULL,  // al-hourani suburban db-mean cone
      0x62566146d6a73233ULL,  // al-hourani suburban db-mean isotropic
      0x46739a25a79b09c6ULL,  // al-hourani suburban power-mean cone
      0xd7813171611925fcULL,  // al-hourani suburban power-mean isotropic
      0xd475eb4757c50ea6ULL,  // al-hourani urban db-mean cone
      0x7714313310b4fb15ULL,  // al-hourani urban db-mean isotropic
      0x97eb3c3c917cc4c8ULL,  // al-hourani urban power-mean cone
      0xd52892bc5d453e4cULL,  // al-hourani urban power-mean isotropic
      0xe2632cbb27c43c57ULL,  // al-hourani dense-urban db-mean cone
      0x9fb2ff2eb7326919ULL,  // al-hourani dense-urban db-mean isotropic
      0xf670e786cdb5f036ULL,  // al-hourani dense-urban power-mean cone
      0x65c042e99c342ab0ULL,  // al-hourani dense-urban power-mean isotropic
      0x8ff16915a906aff2ULL,  // al-hourani highrise-urban db-mean cone
      0xc7ced4f2612fb653ULL,  // al-hourani highrise-urban db-mean isotropic
      0x2114768f207b84efULL,  // al-hourani highrise-urban power-mean cone
      0x024404fe1bcab674ULL,  // al-hourani highrise-urban power-mean isotropic
      0xbac86b1fbc0d92b1ULL,  // 3gpp-uma-av db-mean cone
      0x2423f299de359e39ULL,  // 3gpp-uma-av db-mean isotropic
      0x222ee09b1bb05002ULL,  // 3gpp-uma-av power-mean cone
      0xf785d1653a8f794dULL,  // 3gpp-uma-av power-mean isotropic
      0x6652282902ee2792ULL,  // 3gpp-umi-av db-mean cone
      0x899bdcbf97e3f2fbULL,  // 3gpp-umi-av db-mean isotropic
      0x2b2fdeed884e6520ULL,  // 3gpp-umi-av power-mean cone
      0x921fd90f875e269eULL,  // 3gpp-umi-av power-mean isotropic
      0x4cfd0be11994826bULL,  // paper db-mean cone
      0x532634b5c99048d5ULL,  // paper db-mean isotropic
  };

  std::vector<Variant> variants = AllVariants();
  for (AntennaPattern a : {AntennaPattern::kCone, AntennaPattern::kIsotropic}) {
    variants.push_back({ChannelModel::kPaper, AlHouraniEnvironment::kUrban, LosMode::kDbMean, a});
  }
  const bool print = std::getenv("FWUAV_PRINT_GOLDEN") != nullptr;
  if (print) std::printf("  const std::vector<std::uint64_t> kGolden{\n");
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const std::uint64_t got = GoldenHash(ParamsOf(variants[k]));
    if (print) {
      std::printf("      0x%016llxULL,  // %s\n", static_cast<unsigned long long>(got),
                  Name(variants[k]).c_str());
    } else {
      EXPECT_EQ(got, kGolden.at(k)) << Name(variants[k]);
    }
  }
  if (print) std::printf("  };\n");
}

}  // namespace
}  // namespace fwuav
