#include "agents/heuristics.h"

#include <gtest/gtest.h>

#include <set>

#include "sim/kinematics.h"
#include "sim/scenario.h"

namespace fwuav {
namespace {

Trial ThreeCenters() {
  // Centers (500, 500), (1100, 500), (500, 2500): closest pair 600 m apart -> r = 300 m.
  return ParseScenario(R"({"area_m": 3000, "users": [[100, 100], [2000, 2000]],
      "uavs": [{"center": [500, 500]}, {"center": [1100, 500]}, {"center": [500, 2500]}]})",
                       "t", FlightParams{}, TrialParams{});
}

TEST(HeuristicsTest, EnergySavingRadiusIsHalfTheClosestPairClamped) {
  const FlightParams f;
  Trial t = ThreeCenters();
  EXPECT_DOUBLE_EQ(EnergySavingRadiusM(t, f), 300.0);
  t.center_x_m[1] = 520.0;  // 20 m apart -> 10 m, clamped to r_min = 50
  EXPECT_DOUBLE_EQ(EnergySavingRadiusM(t, f), 50.0);
  t.center_x_m[1] = 2900.0;  // closest pair now (500,500)-(500,2500): 2000 m -> 1000 = r_max
  t.center_y_m[1] = 2900.0;
  EXPECT_DOUBLE_EQ(EnergySavingRadiusM(t, f), 1000.0);
  Trial one = t;
  one.center_x_m.resize(1);
  one.center_y_m.resize(1);
  EXPECT_DOUBLE_EQ(EnergySavingRadiusM(one, f), 1000.0);  // U = 1: r_max
}

TEST(HeuristicsTest, EnergySavingStartsEveryUavAtThatRadius) {
  EnergySavingPolicy p{FlightParams{}};
  const EpisodeStart s = p.Start(ThreeCenters(), 0);
  EXPECT_EQ(s.airframe, Airframe::kFixedWing);
  EXPECT_EQ(s.radius_m, std::vector<double>(3, 300.0));
}

TEST(HeuristicsTest, RandomWalkPicksOnlyActionsInsideBoundsAndAllOfThem) {
  // At r = r_min, h = h_min the valid actions are keep, radius up, height up.
  WorldParams w;
  w.flight.initial_height_m = w.flight.height_min_m;
  Environment env(w);
  Trial t = ThreeCenters();
  t.height_m.assign(3, 20.0);
  RandomWalkPolicy p(w.flight);
  env.Reset(t, p.Start(t, 5));
  std::vector<int> a(3);
  std::set<int> seen;
  for (int k = 0; k < 300; ++k) {
    p.Act(env, a);
    seen.insert(a.begin(), a.end());
  }
  EXPECT_EQ(seen, (std::set<int>{kKeep, kRadiusUp, kHeightUp}));
}

TEST(HeuristicsTest, RandomWalkIsSeededPerEpisode) {
  Environment env(WorldParams{});
  const Trial t = ThreeCenters();
  RandomWalkPolicy p(FlightParams{}), q(FlightParams{});
  std::vector<int> a(3), b(3);
  env.Reset(t, p.Start(t, 17));
  q.Start(t, 17);
  for (int k = 0; k < 20; ++k) {
    p.Act(env, a);
    q.Act(env, b);
    EXPECT_EQ(a, b);
  }
}

TEST(HeuristicsTest, FactoryKnowsTheFourNames) {
  for (const std::string& n : HeuristicNames()) {
    auto p = MakeHeuristic(n, FlightParams{});
    ASSERT_NE(p, nullptr) << n;
    EXPECT_EQ(p->name(), n);
  }
  EXPECT_EQ(MakeHeuristic("ddqn", FlightParams{}), nullptr);
  EXPECT_EQ(HoverPolicy().Start(ThreeCenters(), 0).airframe, Airframe::kQuadcopter);
}

}  // namespace
}  // namespace fwuav
