#include "sim/trial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace fwuav {
namespace {

TEST(TrialTest, AreaSideFollowsUavDensity) {
  // U = 2 at 0.2 /km^2: 10 km^2, L = 3162.28 m; U = 20: 100 km^2, L = 10 km.
  EXPECT_NEAR(AreaSideM(2, 0.2), 3162.2776601683795, 1e-9);
  EXPECT_NEAR(AreaSideM(20, 0.2), 10000.0, 1e-9);
}

TEST(TrialTest, PoissonMeanAndVarianceOverManySeeds) {
  // U = 2: lambda A = 10 /km^2 * 10 km^2 = 100 users. Over 2000 draws the sample mean has
  // standard error sqrt(100 / 2000) = 0.224; accept 5 standard errors (+-1.12). Poisson variance
  // equals the mean: accept the sample variance within 15 % (its relative s.e. is ~3.2 %).
  const int draws = 2000;
  double sum = 0.0, sum2 = 0.0;
  for (int s = 0; s < draws; ++s) {
    Rng rng(DeriveSeed(11, RngStream::kTrial, s));
    const double n = static_cast<double>(PoissonVariate(100.0, rng));
    sum += n;
    sum2 += n * n;
  }
  const double mean = sum / draws;
  const double var = sum2 / draws - mean * mean;
  EXPECT_NEAR(mean, 100.0, 1.12);
  EXPECT_NEAR(var / 100.0, 1.0, 0.15);
}

TEST(TrialTest, PoissonLargeMeanUsesChunksWithoutUnderflow) {
  // U = 100: lambda A = 10 * 500 = 5000 users; s.e. of the mean of 200 draws = 5, accept 25.
  double sum = 0.0;
  for (int s = 0; s < 200; ++s) {
    Rng rng(DeriveSeed(5, RngStream::kTrial, s));
    sum += static_cast<double>(PoissonVariate(5000.0, rng));
  }
  EXPECT_NEAR(sum / 200.0, 5000.0, 25.0);
}

TEST(TrialTest, DrawnUserCountHasMeanLambdaA) {
  // U = 4: area 20 km^2, lambda A = 200; 300 trials: s.e. sqrt(200/300) = 0.816, accept 4.1.
  const TrialParams tp;
  const FlightParams fp;
  double sum = 0.0;
  for (int s = 0; s < 300; ++s) {
    Rng rng(DeriveSeed(3, RngStream::kTrial, s));
    sum += DrawTrial(4, tp, fp, rng).users();
  }
  EXPECT_NEAR(sum / 300.0, 200.0, 4.1);
}

TEST(TrialTest, KMeansRecoversWellSeparatedClusters) {
  // Three tight clusters of 50 points (spread +-10 m) around far-apart centres.
  const double cx[3] = {1000.0, 5000.0, 3000.0}, cy[3] = {1000.0, 1500.0, 6000.0};
  std::vector<double> x, y;
  Rng rng(42);
  for (int c = 0; c < 3; ++c) {
    for (int j = 0; j < 50; ++j) {
      x.push_back(cx[c] + (Uniform01(rng) - 0.5) * 20.0);
      y.push_back(cy[c] + (Uniform01(rng) - 0.5) * 20.0);
    }
  }
  for (int seed = 0; seed < 20; ++seed) {
    Rng r(seed);
    const Centers found = KMeans(x, y, 3, 300, r);
    for (int c = 0; c < 3; ++c) {
      double best = 1e18;
      for (int k = 0; k < 3; ++k)
        best = std::min(best, std::hypot(found.x_m[k] - cx[c], found.y_m[k] - cy[c]));
      EXPECT_LT(best, 5.0) << "seed " << seed << " cluster " << c;
    }
  }
}

TEST(TrialTest, KMeansWithAsManyClustersAsPointsPutsOneOnEach) {
  const std::vector<double> x{0.0, 10.0, 20.0}, y{0.0, 0.0, 0.0};
  Rng rng(1);
  Centers c = KMeans(x, y, 3, 100, rng);
  std::vector<double> sorted = c.x_m;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, x);
}

TEST(TrialTest, NeighboursAreTheSixNearestOrAllOthers) {
  // Centers on a line at x = 0, 1, 2, ..., 9 (times 100 m).
  std::vector<double> x, y(10, 0.0);
  for (int i = 0; i < 10; ++i) x.push_back(100.0 * i);
  const auto nb = NearestNeighbours(x, y, 6);
  EXPECT_EQ(nb[0], (std::vector<int>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(nb[5], (std::vector<int>{4, 6, 3, 7, 2, 8}));  // ties: lower index first
  const auto small = NearestNeighbours(std::span(x).first(3), std::span(y).first(3), 6);
  EXPECT_EQ(small[1], (std::vector<int>{0, 2}));
}

TEST(TrialTest, SameSeedSameTrialDifferentSeedDifferentTrial) {
  const TrialParams tp;
  const FlightParams fp;
  Rng a(DeriveSeed(9, RngStream::kTrial, 0)), b(DeriveSeed(9, RngStream::kTrial, 0)),
      c(DeriveSeed(9, RngStream::kTrial, 1));
  const Trial ta = DrawTrial(10, tp, fp, a), tb = DrawTrial(10, tp, fp, b),
              tc = DrawTrial(10, tp, fp, c);
  EXPECT_EQ(ta.user_x_m, tb.user_x_m);
  EXPECT_EQ(ta.center_x_m, tb.center_x_m);
  EXPECT_EQ(ta.phase_rad, tb.phase_rad);
  EXPECT_NE(ta.user_x_m, tc.user_x_m);
}

TEST(TrialTest, DrawnTrialIsInsideTheAreaWithDefaults) {
  const TrialParams tp;
  const FlightParams fp;
  Rng rng(DeriveSeed(1, RngStream::kTrial, 0));
  const Trial t = DrawTrial(10, tp, fp, rng);
  ASSERT_EQ(t.uavs(), 10);
  for (int j = 0; j < t.users(); ++j) {
    EXPECT_GE(t.user_x_m[j], 0.0);
    EXPECT_LE(t.user_x_m[j], t.area_m);
  }
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(t.radius_m[i], 50.0);
    EXPECT_EQ(t.height_m[i], 100.0);
    EXPECT_GE(t.phase_rad[i], 0.0);
    EXPECT_LT(t.phase_rad[i], 2 * M_PI);
    EXPECT_EQ(t.neighbours[i].size(), 6u);
  }
}

// The paper's PPP trials, as drawn before Thomas users existed (taken from the generator of
// commit cb02eeb): trial.users = ppp must keep every draw, in the same order.
TEST(TrialTest, PppTrialsAreTheGoldenOnes) {
  const TrialParams tp;
  const FlightParams fp;
  {
    Rng rng(DeriveSeed(1, RngStream::kTrial, 0));
    const Trial t = DrawTrial(2, tp, fp, rng);
    ASSERT_EQ(t.users(), 93);
    EXPECT_EQ(t.user_x_m[0], 1206.4805449041094);
    EXPECT_EQ(t.user_y_m[0], 1250.9077400375468);
    EXPECT_EQ(t.user_x_m[1], 110.042867145296);
    EXPECT_EQ(t.user_y_m[1], 1450.1175207071076);
    EXPECT_EQ(t.user_x_m[92], 2750.2237128294282);
    EXPECT_EQ(t.user_y_m[92], 1841.2224356087427);
    EXPECT_DOUBLE_EQ(t.center_x_m[0], 2158.117213177396);
    EXPECT_DOUBLE_EQ(t.center_y_m[0], 910.79844778548249);
    EXPECT_DOUBLE_EQ(t.phase_rad[0], 2.6960036150702242);
  }
  {
    Rng rng(DeriveSeed(1, RngStream::kTrial, 0));
    const Trial t = DrawTrial(6, tp, fp, rng);
    ASSERT_EQ(t.users(), 287);
    EXPECT_EQ(t.user_x_m[0], 2089.6856021173021);
    EXPECT_EQ(t.user_y_m[0], 2166.6357613261921);
    EXPECT_EQ(t.user_x_m[286], 2340.3005777892104);
    EXPECT_EQ(t.user_y_m[286], 4044.1523640587084);
    EXPECT_DOUBLE_EQ(t.center_x_m[0], 2905.2574511941084);
    EXPECT_DOUBLE_EQ(t.center_y_m[0], 2696.4211032586013);
    EXPECT_DOUBLE_EQ(t.phase_rad[0], 3.8800308395072212);
  }
}

TrialParams ThomasParams() {
  TrialParams tp;
  tp.users = UserModel::kThomas;  // lambda_parent 0.5 /km^2, sigma 100 m (the defaults)
  return tp;
}

TEST(TrialTest, ThomasUserCountHasMeanLambdaUserTimesArea) {
  // U = 4: L = sqrt(4 / 0.2) km = 4472.14 m, area 20 km^2, so lambda_user L^2 = 200 users.
  // Parents cover the square widened by 3 sigma, so a user at distance y from an edge misses
  // only the parents beyond 3 sigma + y: the expected loss per edge is
  // sigma * int_3^inf (1 - Phi(z)) dz = sigma (phi(3) - 3 (1 - Phi(3))) = 100 (0.0044318 -
  // 0.0040497) = 0.038 m of the side's 4472 m, 4 edges: a relative loss of 3.4e-5. So
  // E[N] = 200 (1 - 3.4e-5) = 199.993. The count is over-dispersed (each parent brings
  // Poisson(20) users: Var[N] ~ 200 (1 + 20) = 4200 in the bulk), so the test uses the sample
  // standard error: 10000 draws, s.e. ~ sqrt(4200 / 10000) ~ 0.65, accepted within 3 s.e.
  const TrialParams tp = ThomasParams();
  const double area = AreaSideM(4, tp.uav_density_per_km2);
  const int draws = 10000;
  double sum = 0.0, sum2 = 0.0;
  std::vector<double> x, y;
  for (int s = 0; s < draws; ++s) {
    Rng rng(DeriveSeed(7, RngStream::kTrial, s));
    DrawThomasUsers(area, tp, rng, x, y);
    const double n = static_cast<double>(x.size());
    sum += n;
    sum2 += n * n;
  }
  const double mean = sum / draws;
  const double var = (sum2 - draws * mean * mean) / (draws - 1);
  const double se = std::sqrt(var / draws);
  EXPECT_NEAR(mean, 199.993, 3.0 * se);
  EXPECT_LT(se, 1.0);  // the test has power: 3 s.e. < 1.5 % of the mean
  // Clustered, not Poisson: the variance is about 1 + 20 times the mean (a PPP's ratio is 1).
  EXPECT_GT(var / mean, 15.0);
  EXPECT_LT(var / mean, 25.0);
}

// The mean distance from each user to its nearest other user.
double MeanNearestNeighbourM(const std::vector<double>& x, const std::vector<double>& y) {
  double total = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (j != i) best = std::min(best, std::hypot(x[i] - x[j], y[i] - y[j]));
    }
    total += best;
  }
  return total / static_cast<double>(x.size());
}

TEST(TrialTest, ThomasUsersAreInsideTheAreaAndClustered) {
  // A PPP of density lambda has mean nearest-neighbour distance 1 / (2 sqrt(lambda)): lambda =
  // 10 /km^2 = 1e-5 /m^2 gives 1 / (2 * 3.1623e-3) = 158.1 m (a little more in a finite square,
  // where edge users lack neighbours). A hotspot holds ~20 users within ~sigma = 100 m, a local
  // density near its centre of 20 / (2 pi 100^2) = 3.2e-4 /m^2, whose 1 / (2 sqrt) is 28 m; so
  // Thomas users must sit far closer together: below half the PPP's 158.1 m.
  const FlightParams fp;
  const TrialParams thomas = ThomasParams(), ppp;
  double nn_thomas = 0.0, nn_ppp = 0.0;
  const int trials = 60;
  for (int s = 0; s < trials; ++s) {
    Rng a(DeriveSeed(13, RngStream::kTrial, s)), b(DeriveSeed(13, RngStream::kTrial, s));
    const Trial t = DrawTrial(4, thomas, fp, a);
    ASSERT_GE(t.users(), 4);
    ASSERT_EQ(t.uavs(), 4);
    for (int j = 0; j < t.users(); ++j) {
      ASSERT_GE(t.user_x_m[j], 0.0);
      ASSERT_LE(t.user_x_m[j], t.area_m);
      ASSERT_GE(t.user_y_m[j], 0.0);
      ASSERT_LE(t.user_y_m[j], t.area_m);
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(t.center_x_m[i], 0.0);
      EXPECT_LE(t.center_x_m[i], t.area_m);
    }
    nn_thomas += MeanNearestNeighbourM(t.user_x_m, t.user_y_m) / trials;
    const Trial p = DrawTrial(4, ppp, fp, b);
    nn_ppp += MeanNearestNeighbourM(p.user_x_m, p.user_y_m) / trials;
  }
  EXPECT_LT(nn_thomas, 0.5 * 158.1) << nn_thomas;
  EXPECT_NEAR(nn_ppp, 158.1, 0.12 * 158.1) << nn_ppp;  // the measure itself reads a PPP right
}

TEST(TrialTest, ThomasTrialsRepeatFromTheSeed) {
  const FlightParams fp;
  const TrialParams tp = ThomasParams();
  Rng a(DeriveSeed(9, RngStream::kTrial, 0)), b(DeriveSeed(9, RngStream::kTrial, 0));
  const Trial ta = DrawTrial(6, tp, fp, a), tb = DrawTrial(6, tp, fp, b);
  EXPECT_EQ(ta.user_x_m, tb.user_x_m);
  EXPECT_EQ(ta.center_y_m, tb.center_y_m);
  EXPECT_EQ(ta.phase_rad, tb.phase_rad);
}

TEST(TrialTest, StandardNormalPairHasUnitMoments) {
  // 20000 pairs = 40000 variates: the mean's s.e. is 1 / sqrt(40000) = 0.005 (accept 0.02), the
  // variance's s.e. sqrt(2 / 40000) = 0.007 (accept 0.03).
  Rng rng(DeriveSeed(3, RngStream::kTrial, 0));
  double sum = 0.0, sum2 = 0.0;
  const int pairs = 20000;
  for (int k = 0; k < pairs; ++k) {
    const auto [a, b] = StandardNormalPair(rng);
    sum += a + b;
    sum2 += a * a + b * b;
  }
  EXPECT_NEAR(sum / (2 * pairs), 0.0, 0.02);
  EXPECT_NEAR(sum2 / (2 * pairs), 1.0, 0.03);
}

}  // namespace
}  // namespace fwuav
