#include "sim/trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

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

}  // namespace
}  // namespace fwuav
