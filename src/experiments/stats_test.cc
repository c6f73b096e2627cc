#include "experiments/stats.h"

#include <gtest/gtest.h>

#include <vector>

namespace fwuav {
namespace {

TEST(StatsTest, MeanAndCiByHand) {
  // {1, 2, 3, 4}: mean 2.5, s^2 = (2.25 + 0.25 + 0.25 + 2.25) / 3 = 1.6667, s = 1.29099;
  // CI = t_{0.975,3} s / sqrt(4) = 3.182 * 1.29099 / 2 = 2.05397.
  const std::vector<double> v{1, 2, 3, 4};
  const MeanCi m = MeanCi95(v);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  EXPECT_NEAR(m.ci95, 2.05397, 1e-4);
}

TEST(StatsTest, StudentQuantiles) {
  EXPECT_NEAR(StudentT975(1), 12.706, 1e-3);
  EXPECT_NEAR(StudentT975(30), 2.042, 1e-3);
  EXPECT_NEAR(StudentT975(40), 2.0211, 2e-4);   // exact 2.021075
  EXPECT_NEAR(StudentT975(120), 1.9799, 2e-4);  // exact 1.979930
  EXPECT_NEAR(StudentT975(100000), 1.95999, 1e-4);
}

TEST(StatsTest, DegenerateSamples) {
  const std::vector<double> one{3.0}, same{1.0, 1.0, 1.0};
  EXPECT_EQ(MeanCi95(one).ci95, 0.0);
  EXPECT_EQ(MeanCi95(same).ci95, 0.0);
  EXPECT_EQ(MeanCi95(std::vector<double>{}).mean, 0.0);
}

}  // namespace
}  // namespace fwuav
