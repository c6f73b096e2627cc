#include "agents/observer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/scenario.h"
#include "sim/trial.h"
#include "util/rng.h"

namespace fwuav {
namespace {

Trial ThreeUavs() {
  return ParseScenario(R"({"area_m": 3000, "users": [[550, 500], [2000, 550], [900, 900],
      [1500, 2500]], "uavs": [{"center": [500, 500]}, {"center": [2000, 500]},
      {"center": [1500, 2400]}]})",
                       "t", FlightParams{}, TrialParams{});
}

struct World {
  explicit World(int steps)
      : env([&] {
          WorldParams w;
          w.flight.steps = steps;
          return w;
        }()) {
    env.Reset(ThreeUavs());
  }
  Environment env;
};

TEST(ObserverTest, PeekIsWhatObserveWillPushAndHasNoSideEffect) {
  World w(4);
  Observer o(3, 4, Communication::kChosen, DecisionOrder::kRandom);
  o.Start(7);
  o.Measure(w.env);
  o.BeginDecisions();
  std::vector<float> peek(o.observation_size()), again(o.observation_size());
  o.Peek(w.env, 1, peek);
  o.Peek(w.env, 1, again);
  EXPECT_EQ(peek, again);
  const auto pushed = o.Observe(w.env, 1);
  EXPECT_TRUE(std::equal(peek.begin(), peek.end(), pushed.begin()));
  // After the first push all four stacked entries are the first state.
  for (int d = 1; d < 4; ++d) {
    EXPECT_TRUE(std::equal(pushed.begin(), pushed.begin() + kScalarStateFeatures,
                           pushed.begin() + d * kScalarStateFeatures));
  }
}

TEST(ObserverTest, NeighbourSlotsFollowTheCommunicationMode) {
  for (Communication c : {Communication::kChosen, Communication::kNone, Communication::kPrevious}) {
    World w(4);
    Observer o(3, 1, c, DecisionOrder::kFixed);
    o.Start(1);
    o.Measure(w.env);
    o.BeginDecisions();
    EXPECT_EQ(std::vector<int>(o.order().begin(), o.order().end()), (std::vector<int>{0, 1, 2}));
    o.Observe(w.env, 0);
    o.Choose(0, 4);
    const auto s1 = o.Observe(w.env, 1);        // UAV 0 is one of UAV 1's neighbours
    const int slot = 4 + kStateNeighbours + 0;  // the closest neighbour: UAV 0 (1500 m)
    EXPECT_FLOAT_EQ(s1[slot], c == Communication::kChosen ? 1.0f : -1.0f);
    o.Choose(1, 2);
    o.Choose(2, 0);
    o.EndDecisions();
    const std::vector<int> joint(o.chosen().begin(), o.chosen().end());
    w.env.Step(joint);
    o.Measure(w.env);
    o.BeginDecisions();
    const auto s0 = o.Observe(w.env, 0);
    EXPECT_FLOAT_EQ(s0[3], 1.0f);  // its own previous action 4, / 4
    // UAV 0's closest neighbour is UAV 1 (previous action 2).
    EXPECT_FLOAT_EQ(s0[slot], c == Communication::kPrevious ? 0.5f : -1.0f);
  }
}

TEST(ObserverTest, OneHotStatesAreFortyFourFeaturesEachAndPeekStillAgrees) {
  World w(4);
  Observer o(3, 4, Communication::kChosen, DecisionOrder::kFixed, Reward::kLocalChange,
             ActionEncoding::kOneHot);
  EXPECT_EQ(o.state_features(), 44);
  EXPECT_EQ(o.observation_size(), 4 * 44);
  EXPECT_EQ(Observer(3, 4, Communication::kChosen, DecisionOrder::kFixed).observation_size(), 64);
  o.Start(1);
  o.Measure(w.env);
  o.BeginDecisions();
  o.Observe(w.env, 0);
  o.Choose(0, 4);
  std::vector<float> peek(o.observation_size());
  o.Peek(w.env, 1, peek);
  const auto s1 = o.Observe(w.env, 1);
  ASSERT_EQ(s1.size(), 176u);
  EXPECT_TRUE(std::equal(peek.begin(), peek.end(), s1.begin()));
  // No previous action yet: all zeros; UAV 1's closest neighbour, UAV 0, chose 4.
  for (int k = 3; k < 8; ++k) EXPECT_EQ(s1[k], 0.0f) << k;
  const std::vector<float> block(s1.begin() + 14, s1.begin() + 19);
  EXPECT_EQ(block, (std::vector<float>{0, 0, 0, 0, 1}));
  for (int d = 1; d < 4; ++d) {
    EXPECT_TRUE(std::equal(s1.begin(), s1.begin() + 44, s1.begin() + d * 44)) << d;
  }
  o.Choose(1, 2);
  o.Choose(2, 0);
  o.EndDecisions();
  const std::vector<int> joint(o.chosen().begin(), o.chosen().end());
  w.env.Step(joint);
  o.Measure(w.env);
  o.BeginDecisions();
  const auto s0 = o.Observe(w.env, 0);
  const std::vector<float> own(s0.begin() + 3, s0.begin() + 8);
  EXPECT_EQ(own, (std::vector<float>{0, 0, 0, 0, 1}));  // its previous action 4
  // The older stacked entries are the first state (previous action: none).
  for (int k = 44 + 3; k < 44 + 8; ++k) EXPECT_EQ(s0[k], 0.0f) << k;
}

TEST(ObserverTest, RandomOrderIsASeededPermutation) {
  Observer a(3, 1, Communication::kChosen, DecisionOrder::kRandom);
  Observer b(3, 1, Communication::kChosen, DecisionOrder::kRandom);
  a.Start(9);
  b.Start(9);
  std::vector<std::vector<int>> seen;
  for (int t = 0; t < 20; ++t) {
    a.BeginDecisions();
    b.BeginDecisions();
    std::vector<int> order(a.order().begin(), a.order().end());
    EXPECT_EQ(order, std::vector<int>(b.order().begin(), b.order().end()));
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted, (std::vector<int>{0, 1, 2}));
    if (std::find(seen.begin(), seen.end(), order) == seen.end()) seen.push_back(order);
  }
  EXPECT_GT(seen.size(), 3u);
}

// ddqn.reward = team: every agent gets (EEfleet^t - EEfleet^{t-1}) / EEfleet^1 (0 at t = 1),
// EEfleet^t = sum_i R_i^t / sum_i E_i^t, recomputed here from the environment's per-UAV bits and
// joules. With 3 UAVs every UAV's neighbourhood is the whole fleet (six nearest neighbours), so
// the paper's local-change reward must be the same number (up to the order of the sums); with 10
// UAVs on random trials a neighbourhood is 7 of them and the two rewards differ.
TEST(ObserverTest, TeamRewardIsTheFleetEeChangeForEveryAgent) {
  auto fly = [](Environment& env, int uavs, auto&& check) {
    Observer team(uavs, 1, Communication::kChosen, DecisionOrder::kFixed, Reward::kTeam);
    Observer local(uavs, 1, Communication::kChosen, DecisionOrder::kFixed, Reward::kLocalChange);
    team.Start(3);
    local.Start(3);
    double first = 0.0, previous = 0.0;
    std::vector<int> actions(static_cast<std::size_t>(uavs));
    for (int step = 0;; ++step) {
      team.Measure(env);
      local.Measure(env);
      double bits = 0.0, joules = 0.0;
      for (int i = 0; i < uavs; ++i) bits += env.throughput_bits()[i], joules += env.energy_j()[i];
      const double ee = bits / joules;
      if (env.t() == 1) first = ee;
      const double expected = env.t() == 1 ? 0.0 : (ee - previous) / first;
      previous = ee;
      for (int i = 0; i < uavs; ++i) {
        ASSERT_EQ(team.rewards()[i], team.rewards()[0]);
        EXPECT_NEAR(team.rewards()[i], expected, 1e-12 * std::max(1.0, std::abs(expected)));
      }
      check(team.rewards(), local.rewards(), env.t());
      if (env.done()) break;
      for (int i = 0; i < uavs; ++i) actions[i] = (step + i) % kNumActions;  // all five, mixed
      team.BeginDecisions();
      local.BeginDecisions();
      team.EndDecisions();
      local.EndDecisions();
      env.Step(actions);
    }
  };
  World w(12);
  int nonzero = 0;
  fly(w.env, 3, [&](auto team, auto local, int) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(team[i], local[i], 1e-12);
    nonzero += team[0] != 0.0;
  });
  EXPECT_GT(nonzero, 5);
  WorldParams params;
  params.flight.steps = 12;
  Environment env(params);
  Rng rng(DeriveSeed(21, RngStream::kTrial, 0));
  env.Reset(DrawTrial(10, TrialParams{}, params.flight, rng));
  double largest_gap = 0.0;
  fly(env, 10, [&](auto team, auto local, int) {
    for (int i = 0; i < 10; ++i) largest_gap = std::max(largest_gap, std::abs(team[i] - local[i]));
  });
  EXPECT_GT(largest_gap, 1e-4);
}

}  // namespace
}  // namespace fwuav
