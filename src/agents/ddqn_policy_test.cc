#include "agents/ddqn_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "agents/ddqn_test_util.h"
#include "sim/scenario.h"

namespace fwuav {
namespace {

Trial TwoUavs() {
  return ParseScenario(R"({"area_m": 3000, "users": [[550, 500], [2000, 550], [900, 900]],
      "uavs": [{"center": [500, 500]}, {"center": [2000, 500], "phase_rad": 1.5707963267948966}]})",
                       "t", FlightParams{}, TrialParams{});
}

TEST(DdqnPolicyTest, EpsilonScheduleIsMultiplicativeWithAFloor) {
  DdqnParams p;  // decay 0.99995, floor 0.001
  EXPECT_DOUBLE_EQ(NextEpsilon(1.0, p), 0.99995);
  double e = 1.0;
  for (int k = 0; k < 1000; ++k) e = NextEpsilon(e, p);
  EXPECT_NEAR(e, std::pow(0.99995, 1000), 1e-12);  // 0.951229
  EXPECT_DOUBLE_EQ(NextEpsilon(0.001, p), 0.001);
  EXPECT_DOUBLE_EQ(NextEpsilon(0.00100004, p), 0.001);  // 0.00100004 * 0.99995 = 0.00099999
}

TEST(DdqnPolicyTest, RewardIsTheRelativeChangeOfNeighbourhoodEe) {
  WorldParams w;
  w.flight.steps = 3;
  Environment env(w);
  DdqnFleet fleet(SmallParams(), 2, 5);
  DdqnPolicy policy(fleet, DdqnPolicy::Mode::kTrain);
  const Trial trial = TwoUavs();
  env.Reset(trial, policy.Start(trial, 1));
  std::vector<int> a(2);
  // t = 1: EEloc^1 of both agents = (R_0 + R_1) / (E_0 + E_1) (each is the other's neighbour).
  const double loc1 = (env.throughput_bits()[0] + env.throughput_bits()[1]) /
                      (env.energy_j()[0] + env.energy_j()[1]);
  policy.Act(env, a);
  EXPECT_EQ(policy.last_rewards()[0], 0.0);
  env.Step(a);
  const double loc2 = (env.throughput_bits()[0] + env.throughput_bits()[1]) /
                      (env.energy_j()[0] + env.energy_j()[1]);
  policy.Act(env, a);
  // rho^2 = (EEloc^2 - EEloc^1) / EEloc^1.
  EXPECT_NEAR(policy.last_rewards()[0], (loc2 - loc1) / loc1, 1e-12);
  EXPECT_NEAR(policy.last_rewards()[1], (loc2 - loc1) / loc1, 1e-12);
  EXPECT_EQ(fleet.learner(0).replay().size(), 1);  // the transition t=1 -> t=2
  env.Step(a);
  policy.Finish(env);
  EXPECT_EQ(fleet.learner(1).replay().size(), 2);  // T - 1 transitions per episode
  EXPECT_EQ(fleet.timesteps(), 2);
  EXPECT_DOUBLE_EQ(fleet.epsilon(), 0.99995 * 0.99995);
}

TEST(DdqnPolicyTest, SaveLoadRoundTripAndFleetSizeMismatch) {
  DdqnFleet a(SmallParams(), 2, 5);
  a.set_epsilon(0.123456789);
  TensorMap m;
  a.Save(m);
  DdqnFleet b(SmallParams(), 2, 99);
  b.Load(m);
  EXPECT_EQ(b.epsilon(), 0.123456789);
  float s[64] = {0.1f, 0.2f};
  EXPECT_EQ(a.learner(1).GreedyAction(s), b.learner(1).GreedyAction(s));
  DdqnFleet c(SmallParams(), 3, 5);
  EXPECT_THROW(c.Load(m), FormatError);
}

TEST(DdqnPolicyTest, GreedyModeIsDeterministicPerEpisodeSeed) {
  Environment env(WorldParams{});
  DdqnFleet fleet(SmallParams(), 2, 5);
  DdqnPolicy p(fleet, DdqnPolicy::Mode::kGreedy);
  const Trial trial = TwoUavs();
  std::vector<int> a(2), b(2);
  env.Reset(trial, p.Start(trial, 3));
  p.Act(env, a);
  env.Reset(trial, p.Start(trial, 3));
  p.Act(env, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(fleet.learner(0).replay().size(), 0);
  EXPECT_EQ(fleet.epsilon(), 1.0);
}

// Trains a one-hot fleet for a few short episodes, then plays one greedy episode; returns the
// saved tensors and the greedy actions.
std::pair<TensorMap, std::vector<int>> TrainOneHot(std::uint64_t seed) {
  WorldParams w;
  w.flight.steps = 12;
  Environment env(w);
  DdqnParams p = SmallParams();
  p.action_encoding = ActionEncoding::kOneHot;
  DdqnFleet fleet(p, 2, seed);
  const Trial trial = TwoUavs();
  std::vector<int> a(2);
  {
    DdqnPolicy train(fleet, DdqnPolicy::Mode::kTrain);
    for (int e = 0; e < 3; ++e) {
      env.Reset(trial, train.Start(trial, 10 + e));
      while (!env.done()) {
        train.Act(env, a);
        env.Step(a);
      }
      train.Finish(env);
    }
  }
  EXPECT_GT(fleet.learner(0).gradient_steps(), 0);
  std::vector<int> greedy;
  DdqnPolicy eval(fleet, DdqnPolicy::Mode::kGreedy);
  env.Reset(trial, eval.Start(trial, 99));
  while (!env.done()) {
    eval.Act(env, a);
    greedy.insert(greedy.end(), a.begin(), a.end());
    env.Step(a);
  }
  TensorMap m;
  fleet.Save(m);
  return {std::move(m), greedy};
}

TEST(DdqnPolicyTest, OneHotTrainingAndEvaluationAreDeterministic) {
  const auto [m1, greedy1] = TrainOneHot(5);
  const auto [m2, greedy2] = TrainOneHot(5);
  EXPECT_EQ(greedy1, greedy2);
  EXPECT_EQ(SerializeSafetensors(m1), SerializeSafetensors(m2));
  // The network input is state_stack x 44.
  EXPECT_EQ(m1.tensors.at("agent0.replay.state").shape, (std::vector<std::int64_t>{64, 4 * 44}));
}

TEST(DdqnPolicyTest, OneHotCheckpointDoesNotLoadIntoAScalarFleet) {
  DdqnParams one_hot = SmallParams();
  one_hot.action_encoding = ActionEncoding::kOneHot;
  TensorMap m;
  DdqnFleet(one_hot, 2, 5).Save(m);
  DdqnFleet scalar(SmallParams(), 2, 5);
  try {
    scalar.Load(m);
    ADD_FAILURE() << "a one-hot checkpoint loaded into a scalar fleet";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("agent0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("176"), std::string::npos) << e.what();
  }
  DdqnFleet(SmallParams(), 2, 5).Save(m);
  DdqnFleet again(one_hot, 2, 5);
  EXPECT_THROW(again.Load(m), FormatError);
}

TEST(DdqnParams, LearnerConfigFromDefaultsIsThePapers) {
  DdqnParams p;
  LearnerConfig c = LearnerConfigFromDdqnParams(p);
  EXPECT_EQ(c.shape, NetworkShape{});
  EXPECT_EQ(c.batch_size, 1000);
  EXPECT_EQ(c.replay_capacity, 5000);
  EXPECT_EQ(c.target_period, 1000);
  EXPECT_DOUBLE_EQ(c.adam.learning_rate, 5e-5);
  EXPECT_DOUBLE_EQ(c.discount, 0.1);
  EXPECT_EQ(c.loss, LossKind::kMse);
  p.loss = LossKind::kHuber;
  EXPECT_EQ(LearnerConfigFromDdqnParams(p).loss, LossKind::kHuber);
  p.batch_size = 0;
  EXPECT_THROW(LearnerConfigFromDdqnParams(p), std::invalid_argument);
}

}  // namespace
}  // namespace fwuav
