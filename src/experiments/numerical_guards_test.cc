// Extreme but valid inputs (issue: numerical guards) run without NaN/Inf in any output: h = h_min
// with a user directly below, r = r_max, one user, U = 1, a user exactly at a UAV's horizontal
// position, all users in one spot, more UAVs than distinct user positions; every heuristic and
// a training ddqn.
#include <gtest/gtest.h>

#include <cmath>

#include "agents/ddqn_policy.h"
#include "agents/heuristics.h"
#include "experiments/episode.h"
#include "experiments/simulate.h"
#include "sim/scenario.h"

namespace fwuav {
namespace {

void ExpectFinite(const EpisodeResult& r, const std::string& what) {
  EXPECT_TRUE(std::isfinite(r.throughput_bits) && r.throughput_bits >= 0.0) << what;
  EXPECT_TRUE(std::isfinite(r.energy_j) && r.energy_j > 0.0) << what;
  EXPECT_TRUE(std::isfinite(r.ee_bits_per_j)) << what;
  EXPECT_TRUE(std::isfinite(r.norm_ee) && std::isfinite(r.norm_energy) &&
              std::isfinite(r.norm_throughput))
      << what;
}

void RunAll(const Config& config, const Trial& trial, const std::string& what) {
  Environment env(WorldOf(config));
  std::vector<StepRecord> steps;
  EpisodeResult baseline;
  for (const std::string& name : HeuristicNames()) {
    auto p = MakeHeuristic(name, config.flight);
    EpisodeResult r = RunEpisode(env, *p, trial, 3, 0, &steps);
    if (name == "min-radius") baseline = r;
    Normalise(r, baseline);
    ExpectFinite(r, what + " / " + name);
  }
  DdqnParams dp = config.ddqn;
  dp.batch_size = 4;
  dp.warmup_transitions = 4;
  dp.replay_capacity = 16;
  DdqnFleet fleet(dp, trial.uavs(), 1);
  DdqnPolicy ddqn(fleet, DdqnPolicy::Mode::kTrain);
  for (int e = 0; e < 2; ++e) {
    EpisodeResult r = RunEpisode(env, ddqn, trial, 3 + e, e, &steps);
    Normalise(r, baseline);
    ExpectFinite(r, what + " / ddqn");
  }
  for (const StepRecord& s : steps) {
    ASSERT_TRUE(std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.speed_mps) &&
                std::isfinite(s.throughput_bits) && std::isfinite(s.energy_j))
        << what << " / " << s.strategy << " t=" << s.t;
  }
  for (float v : fleet.learner(0).online().parameters()) ASSERT_TRUE(std::isfinite(v)) << what;
}

Trial Scenario(const std::string& json, const Config& c) {
  return ParseScenario(json, "guards", c.flight, c.trial);
}

TEST(NumericalGuardsTest, ExtremeButValidInputsStayFinite) {
  Config c;
  c.flight.steps = 12;
  c.flight.initial_height_m = c.flight.height_min_m;
  // One UAV at h = h_min, one user exactly below its orbit start (d = 0), at r = r_min.
  RunAll(
      c,
      Scenario(R"({"area_m": 1000, "users": [[550, 500]], "uavs": [{"center": [500, 500]}]})", c),
      "U=1, user below, h_min");
  // r = r_max, user exactly at the center (the UAV never passes over it).
  RunAll(c,
         Scenario(R"({"area_m": 3000, "users": [[1500, 1500]],
                         "uavs": [{"center": [1500, 1500], "radius_m": 1000, "height_m": 300}]})",
                  c),
         "r_max, one user");
  // Every user in one spot, several UAVs on that same center.
  RunAll(c,
         Scenario(R"({"area_m": 100, "users": [[50, 50], [50, 50], [50, 50]],
                         "uavs": [{"center": [50, 50]}, {"center": [50, 50]}, {"center": [50, 50]}]})",
                  c),
         "one cluster, coincident centers");
  // A user at the area's corner, UAVs at the corners.
  RunAll(c,
         Scenario(R"({"area_m": 10, "users": [[0, 0], [10, 10]],
                         "uavs": [{"center": [0, 0]}, {"center": [10, 10], "phase_rad": 3.14159}]})",
                  c),
         "corners");
}

TEST(NumericalGuardsTest, KMeansWithMoreClustersThanDistinctPoints) {
  // 6 users at 2 distinct positions, k = 4: k-means++ must still return 4 finite centers.
  const std::vector<double> x{10, 10, 10, 900, 900, 900}, y{10, 10, 10, 900, 900, 900};
  Rng rng(3);
  const Centers centers = KMeans(x, y, 4, 100, rng);
  ASSERT_EQ(centers.x_m.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(std::isfinite(centers.x_m[i]) && std::isfinite(centers.y_m[i]));
  Config c;
  c.flight.steps = 8;
  Trial t;
  t.area_m = 1000;
  t.user_x_m = x;
  t.user_y_m = y;
  t.center_x_m = centers.x_m;
  t.center_y_m = centers.y_m;
  t.phase_rad.assign(4, 0.0);
  t.radius_m.assign(4, c.flight.radius_min_m);
  t.height_m.assign(4, c.flight.initial_height_m);
  t.neighbours = NearestNeighbours(t.center_x_m, t.center_y_m, 6);
  RunAll(c, t, "U > distinct user positions");
}

TEST(NumericalGuardsTest, TinyDensityRedrawsUntilEnoughUsers) {
  Config c;
  // lambda A = 0.5 users for U = 2: most draws have N < U. ValidateConfig refuses such a density
  // (user < UAV density); DrawTrial itself still redraws.
  c.trial.user_density_per_km2 = 0.05;
  c.flight.steps = 5;
  const Trial t = EpisodeTrial(c, 2, 1, 0);
  EXPECT_GE(t.users(), 2);
  RunAll(c, t, "redrawn sparse trial");
}

}  // namespace
}  // namespace fwuav
