#include "nn/adam.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace fwuav {
namespace {

TEST(Adam, TwoStepsMatchHandComputedValues) {
  // lr = 0.1, β1 = 0.9, β2 = 0.999, ε = 1e-8; θ = (1, −2).
  // Step 1, g = (0.5, −0.1): m = 0.1 g = (0.05, −0.01), v = 0.001 g² = (2.5e-4, 1e-5),
  //   m̂ = m / 0.1 = g, v̂ = v / 0.001 = g²  →  Δ = lr g / (|g| + ε) ≈ (0.1, −0.1),
  //   θ = (0.9, −1.9) (to 2e-8).
  // Step 2, g = (0.5, 0.3): m = 0.9 m + 0.1 g = (0.095, 0.021), v = 0.999 v + 0.001 g² =
  //   (4.9975e-4, 9.999e-5); 1 − β1² = 0.19, 1 − β2² = 0.001999;
  //   m̂ = (0.5, 0.11052632), v̂ = (0.25, 0.05002001), sqrt v̂ = (0.5, 0.22365154),
  //   Δ = 0.1 m̂ / sqrt v̂ = (0.1, 0.04941898)  →  θ = (0.8, −1.94941898).
  Adam adam(2, {0.1, 0.9, 0.999, 1e-8});
  std::vector<float> theta = {1.0f, -2.0f};
  adam.Step(theta, std::vector<float>{0.5f, -0.1f});
  EXPECT_EQ(adam.step(), 1);
  EXPECT_NEAR(adam.m()[0], 0.05f, 1e-7);
  EXPECT_NEAR(adam.m()[1], -0.01f, 1e-7);
  EXPECT_NEAR(adam.v()[0], 2.5e-4f, 1e-9);
  EXPECT_NEAR(adam.v()[1], 1e-5f, 1e-10);
  EXPECT_NEAR(theta[0], 0.9f, 1e-6);
  EXPECT_NEAR(theta[1], -1.9f, 1e-6);
  adam.Step(theta, std::vector<float>{0.5f, 0.3f});
  EXPECT_EQ(adam.step(), 2);
  EXPECT_NEAR(adam.m()[0], 0.095f, 1e-7);
  EXPECT_NEAR(adam.m()[1], 0.021f, 1e-7);
  EXPECT_NEAR(adam.v()[0], 4.9975e-4f, 1e-9);
  EXPECT_NEAR(adam.v()[1], 9.999e-5f, 1e-10);
  EXPECT_NEAR(theta[0], 0.8f, 1e-6);
  EXPECT_NEAR(theta[1], -1.94941898f, 1e-6);
}

TEST(Adam, RejectsBadSettingsAndSizes) {
  EXPECT_THROW(Adam(2, {0.0, 0.9, 0.999, 1e-7}), std::invalid_argument);
  EXPECT_THROW(Adam(2, {1e-3, 1.0, 0.999, 1e-7}), std::invalid_argument);
  EXPECT_THROW(Adam(2, {1e-3, 0.9, 0.999, 0.0}), std::invalid_argument);
  Adam adam(2, {});
  std::vector<float> theta(3);
  EXPECT_THROW(adam.Step(theta, std::vector<float>(3)), std::invalid_argument);
}

}  // namespace
}  // namespace fwuav
