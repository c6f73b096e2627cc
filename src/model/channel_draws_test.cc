// LosMode::kSampled's draws (channel_draws.h, model.md §11): Philox4x32-10 against Random123's
// known-answer vectors, the geometry keying, and the laws of the LoS state, the shadowing and the
// received power over 10^5 independent links.
#include "model/channel_draws.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "model/air_to_ground.h"
#include "model/channel.h"

namespace fwuav {
namespace {

// Random123 1.14's kat_vectors, "philox4x32 10" lines: counter, key -> output.
TEST(ChannelDrawsTest, Philox4x32x10MatchesRandom123KnownAnswers) {
  using C = std::array<std::uint32_t, 4>;
  using K = std::array<std::uint32_t, 2>;
  EXPECT_EQ(Philox4x32x10(C{0, 0, 0, 0}, K{0, 0}),
            (C{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}));
  EXPECT_EQ(
      Philox4x32x10(C{0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, K{0xffffffff, 0xffffffff}),
      (C{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}));
  EXPECT_EQ(
      Philox4x32x10(C{0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, K{0xa4093822, 0x299f31d0}),
      (C{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
}

TEST(ChannelDrawsTest, CellsAndCounterLayout) {
  const ChannelCell c = CellOf(-0.5, 149.9, 105.0, 50.0);
  EXPECT_EQ(c.x, -1);
  EXPECT_EQ(c.y, 2);
  EXPECT_EQ(c.h, 10);
  EXPECT_EQ(DrawCounter(7, c, DrawPurpose::kShadowing),
            (std::array<std::uint32_t, 4>{7, 0xffffffffu, 2, (10u << 8) | 1u}));
  const ChannelCell far = CellOf(1e300, -1e300, -1e300, 1.0);
  EXPECT_EQ(far.x, 2147483647);
  EXPECT_EQ(far.y, -2147483647 - 1);
  EXPECT_EQ(far.h, -8388608);
}

TEST(ChannelDrawsTest, DrawsAreKeyedOnGeometryNotTime) {
  const std::uint64_t seed = 0x0123456789abcdefULL;
  const ChannelCell a = CellOf(1010.0, 2040.0, 101.0, 50.0);
  const LinkDraws first = DrawLink(seed, 3, a, true);
  // The same cell later (another point in it), or by another UAV: the same draws, bit for bit.
  const LinkDraws again = DrawLink(seed, 3, CellOf(1049.9, 2000.1, 109.9, 50.0), true);
  EXPECT_EQ(first.u_los, again.u_los);
  EXPECT_EQ(first.normal, again.normal);
  // Neighbouring cells, another user, another seed: different draws.
  for (const LinkDraws& other : {DrawLink(seed, 3, CellOf(1050.0, 2040.0, 101.0, 50.0), true),
                                 DrawLink(seed, 3, CellOf(1010.0, 2050.0, 101.0, 50.0), true),
                                 DrawLink(seed, 3, CellOf(1010.0, 2040.0, 110.0, 50.0), true),
                                 DrawLink(seed, 4, a, true), DrawLink(seed + 1, 3, a, true)}) {
    EXPECT_NE(other.u_los, first.u_los);
    EXPECT_NE(other.normal, first.normal);
  }
  // Different cells look independent: the correlation of u over 10^5 pairs of neighbouring
  // cells is within 3 standard errors of 0 (SE of a correlation of independent variables
  // = 1/sqrt(n) = 0.0032).
  const int n = 100000;
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (int k = 0; k < n; ++k) {
    const double x = DrawLink(seed, k, ChannelCell{5, 5, 10}, false).u_los;
    const double y = DrawLink(seed, k, ChannelCell{6, 5, 10}, false).u_los;
    sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
  }
  const double cov = sxy / n - (sx / n) * (sy / n);
  const double r = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
  EXPECT_LT(std::abs(r), 3.0 / std::sqrt(n)) << r;
}

// 10^5 links at one geometry (user index k = independent keys): the LoS fraction, the shadowing's
// mean and standard deviation and the mean received power against their laws, each within 3
// standard errors.
TEST(ChannelDrawsTest, SampledLinksFollowTheirLaws) {
  constexpr int kN = 100000;
  ChannelParams p;
  p.model = ChannelModel::kUmaAv;
  p.los = LosMode::kSampled;
  p.antenna = AntennaPattern::kIsotropic;
  p.channel_seed = 42;
  const double d = 500.0, h = 50.0;
  const LinkLossDb link = UmaAvLossDb(d, h, p.carrier_ghz);
  ASSERT_GT(link.p_los, 0.5);
  ASSERT_LT(link.p_los, 0.95);
  const ChannelCell cell = CellOf(0.0, 0.0, h, p.decorrelation_m);
  double los = 0, sz = 0, szz = 0, s_sum = 0, s_sq = 0;
  for (int k = 0; k < kN; ++k) {
    const LinkDraws dr = DrawLink(p.channel_seed, k, cell, true);
    los += dr.u_los < link.p_los;
    sz += dr.normal;
    szz += dr.normal * dr.normal;
    const double s = SampledReceivedPowerW(p, k, d, 0.0, 0.0, 0.0, h);
    s_sum += s;
    s_sq += s * s;
  }
  // LoS fraction: Bernoulli, SE = sqrt(P (1 - P) / N) (0.00099 at P = 0.889).
  const double se_p = std::sqrt(link.p_los * (1 - link.p_los) / kN);
  EXPECT_NEAR(los / kN, link.p_los, 3 * se_p);
  // Normal mean: SE = 1/sqrt(N) = 0.0032; variance: SE of the sample variance of a standard
  // normal = sqrt(2/N) = 0.0045, so the standard deviation's SE = sqrt(2/N)/2 = 0.0022.
  const double mean_z = sz / kN;
  const double sd_z = std::sqrt(szz / kN - mean_z * mean_z);
  EXPECT_NEAR(mean_z, 0.0, 3 / std::sqrt(kN));
  EXPECT_NEAR(sd_z, 1.0, 3 * std::sqrt(2.0 / kN) / 2);
  // Mean received power: E S = P E[S_LoS] + (1 - P) E[S_NLoS], with lognormal shadowing
  // E 10^(-(PL + sigma z)/10) = 10^(-PL/10) exp((sigma ln10/10)^2 / 2); with sigma = 0 this is
  // the power-mean model's. SE = sample standard deviation / sqrt(N).
  const auto lognormal = [](double pl_db, double sigma_db) {
    const double s = sigma_db * std::log(10.0) / 10.0;
    return std::pow(10.0, -pl_db / 10.0) * std::exp(s * s / 2.0);
  };
  const double expected = link.p_los * lognormal(link.los_db, link.sigma_los_db) +
                          (1 - link.p_los) * lognormal(link.nlos_db, link.sigma_nlos_db);
  const double mean_s = s_sum / kN;
  const double se_s = std::sqrt((s_sq / kN - mean_s * mean_s) / kN);
  EXPECT_NEAR(mean_s, expected, 3 * se_s) << "relative SE " << se_s / mean_s;
  std::printf(
      "uma-av h=50 d=500: LoS %.5f (P %.5f, SE %.5f); z mean %.5f sd %.5f; "
      "mean S / law %.5f (rel. SE %.5f)\n",
      los / kN, link.p_los, se_p, mean_z, sd_z, mean_s / expected, se_s / mean_s);
}

TEST(ChannelDrawsTest, AlHouraniSampledMeanPowerIsThePowerMeanModels) {
  constexpr int kN = 100000;
  ChannelParams p;
  p.model = ChannelModel::kAlHourani;
  p.los = LosMode::kSampled;
  p.channel_seed = 7;
  const double d = 100.0, h = 100.0;
  ChannelParams pm = p;
  pm.los = LosMode::kPowerMean;
  const double power_mean = ReceivedPowerW(d, h, pm);
  double sum = 0, sq = 0;
  for (int k = 0; k < kN; ++k) {
    const double s = SampledReceivedPowerW(p, k, 0.0, d, 0.0, 0.0, h);
    sum += s;
    sq += s * s;
  }
  // No shadowing: S is S_LoS or S_NLoS; SE = sample standard deviation / sqrt(N).
  const double mean = sum / kN;
  const double se = std::sqrt((sq / kN - mean * mean) / kN);
  EXPECT_NEAR(mean, power_mean, 3 * se);
  std::printf("al-hourani urban h=100 d=100: mean S / power-mean %.6f (rel. SE %.6f)\n",
              mean / power_mean, se / mean);
}

// The kernel (ReceivedPowersW, ChannelStep) against the scalar reference SampledReceivedPowerW:
// the same LoS decisions (the LoS and NLoS powers differ by dB, far beyond the bound) and each
// power within 2e-8 relative (the §11 kernels' final Exp2Short, 7.7e-9, and Log2Short's
// 1.03e-9 absolute in log2 d3D^2 times a slope <= 2.3; P_LoS in full double precision).
TEST(ChannelDrawsTest, KernelMatchesScalarReference) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(0.0, 3000.0), height(20.0, 300.0);
  double worst = 0.0;
  int los_links = 0, links = 0;
  for (ChannelModel m : {ChannelModel::kAlHourani, ChannelModel::kUmaAv, ChannelModel::kUmiAv}) {
    for (AntennaPattern a : {AntennaPattern::kCone, AntennaPattern::kIsotropic}) {
      ChannelParams p;
      p.model = m;
      p.antenna = a;
      p.los = LosMode::kSampled;
      p.channel_seed = rng();
      const std::size_t n = 301;
      std::vector<double> x(n), y(n), out(n);
      for (std::size_t j = 0; j < n; ++j) x[j] = pos(rng), y[j] = pos(rng);
      const std::size_t u = 5;
      std::vector<double> ux(u), uy(u), uh(u);
      for (int rep = 0; rep < 20; ++rep) {
        for (std::size_t i = 0; i < u; ++i) ux[i] = pos(rng), uy[i] = pos(rng), uh[i] = height(rng);
        std::vector<double> total(n, 0.0), best(n, -1.0);
        for (std::size_t i = 0; i < u; ++i) {
          ReceivedPowersW(p, x, y, ux[i], uy[i], uh[i], out);
          for (std::size_t j = 0; j < n; ++j) {
            const double ref = SampledReceivedPowerW(p, static_cast<std::uint32_t>(j), x[j], y[j],
                                                     ux[i], uy[i], uh[i]);
            worst = std::max(worst, std::abs(out[j] / ref - 1.0));
            ++links;
            const double dx = x[j] - ux[i], dy = y[j] - uy[i];
            const LinkLossDb l = ModelLinkLossDb(std::sqrt(dx * dx + dy * dy), uh[i], p);
            los_links += DrawLink(p.channel_seed, static_cast<std::uint32_t>(j),
                                  CellOf(ux[i], uy[i], uh[i], p.decorrelation_m), false)
                             .u_los < l.p_los;
            total[j] += ref;
            best[j] = std::max(best[j], ref);
          }
        }
        LinkWorkspace ws;
        std::vector<double> bits(u);
        std::vector<std::int32_t> served(u);
        ChannelStep(p, 2.0, x, y, ux, uy, uh, ws, bits, served);
        for (std::size_t j = 0; j < n; ++j) {
          EXPECT_NEAR(ws.total_w[j] / total[j], 1.0, 2e-8);
          EXPECT_NEAR(ws.best_w[j] / best[j], 1.0, 2e-8);
        }
      }
    }
  }
  EXPECT_LT(worst, 2e-8);
  EXPECT_GT(los_links, 0);
  EXPECT_LT(los_links, links);
  std::printf("sampled kernel vs reference: worst relative %.3g over %d links (%d LoS)\n", worst,
              links, los_links);
}

}  // namespace
}  // namespace fwuav
