// The target-network updates of DqnLearner: hard copies every target_period gradient steps
// (target_tau = 0) and Polyak averaging after every gradient step (target_tau > 0).
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "nn/dqn_learner.h"

namespace fwuav {
namespace {

LearnerConfig TinyConfig(double tau) {
  LearnerConfig c;
  c.shape.input_size = 8;
  c.shape.trunk = {16};
  c.shape.value = {8};
  c.shape.advantage = {8};
  c.batch_size = 16;
  c.replay_capacity = 32;
  c.warmup_transitions = 16;
  c.target_period = 1;  // would hard-copy after every step if tau were 0
  c.target_tau = tau;
  return c;
}

void Fill(DqnLearner& learner, int n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> s(8), s2(8);
  for (int i = 0; i < n; ++i) {
    for (float& x : s) x = u(rng);
    for (float& x : s2) x = u(rng);
    learner.Store(s, i % 5, u(rng), s2);
  }
}

TEST(DqnTargetTest, PolyakAveragesAfterEveryGradientStep) {
  DqnLearner learner(TinyConfig(0.25), 3);
  Fill(learner, 16);
  // Make the target differ from the online network, so that both terms of the average count.
  for (float& w : learner.mutable_online().parameters()) w *= 0.5f;
  const std::vector<float> target_before(learner.target().parameters().begin(),
                                         learner.target().parameters().end());
  ASSERT_TRUE(learner.Learn().has_value());
  const auto online = learner.online().parameters();
  const auto target = learner.target().parameters();
  ASSERT_EQ(target.size(), target_before.size());
  int differing = 0;
  for (std::size_t k = 0; k < target.size(); ++k) {
    // The learner's order of operations (-ffp-contract=off: no fused multiply-add), e.g. for
    // online 0.5 and target 0.1: 0.25 x 0.5 + 0.75 x 0.1 = 0.125 + 0.075 = 0.2.
    const float expected = 0.25f * online[k] + 0.75f * target_before[k];
    ASSERT_EQ(target[k], expected) << "parameter " << k;
    differing += target[k] != online[k];
  }
  EXPECT_GT(differing, 0);
  EXPECT_EQ(learner.target_syncs(), 0);  // target_period is ignored
  EXPECT_EQ(learner.gradient_steps(), 1);
}

TEST(DqnTargetTest, TauOneCopiesAndTauZeroKeepsTheHardCopies) {
  DqnLearner one(TinyConfig(1.0), 3);
  Fill(one, 16);
  ASSERT_TRUE(one.Learn().has_value());
  const auto online = one.online().parameters();
  const auto target = one.target().parameters();
  for (std::size_t k = 0; k < target.size(); ++k) ASSERT_EQ(target[k], online[k]);

  DqnLearner hard(TinyConfig(0.0), 3);
  Fill(hard, 16);
  ASSERT_TRUE(hard.Learn().has_value());
  EXPECT_EQ(hard.target_syncs(), 1);  // target_period = 1
}

TEST(DqnTargetTest, TauOutsideTheUnitIntervalIsRefused) {
  EXPECT_THROW(TinyConfig(-0.1).Validate(), std::invalid_argument);
  EXPECT_THROW(TinyConfig(1.5).Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace fwuav
