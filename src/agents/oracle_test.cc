#include "agents/oracle.h"

#include <gtest/gtest.h>

#include "agents/heuristics.h"
#include "agents/oracle_transit.h"
#include "sim/kinematics.h"
#include "sim/trial.h"

namespace fwuav {
namespace {

EpisodeStart Fly(Environment& env, Policy& p, const Trial& t, double& ee) {
  EpisodeStart s = p.Start(t, 1);
  env.Reset(t, s);
  std::vector<int> a(t.uavs());
  while (!env.done()) {
    p.Act(env, a);
    env.Step(a);
  }
  ee = env.ee_bits_per_j();
  return s;
}

TEST(OracleTest, OneUavChoiceMatchesExhaustiveSearchOnTheRealEnvironment) {
  WorldParams w;
  w.flight.steps = 6;
  Rng rng(DeriveSeed(4, RngStream::kTrial, 0));
  TrialParams tp;
  const Trial trial = DrawTrial(1, tp, w.flight, rng);
  OraclePolicy oracle(w);
  Environment env(w);
  double oracle_ee = 0.0;
  const EpisodeStart chosen = Fly(env, oracle, trial, oracle_ee);
  // Exhaustive search over the whole action grid, each candidate flown in the Environment.
  double best = -1.0, best_r = 0.0, best_h = 0.0;
  for (double r : oracle.RadiusGrid(trial)) {
    for (double h : oracle.HeightGrid(trial, 0)) {
      env.Reset(trial, {Airframe::kFixedWing, {r}, {h}});
      const int keep[1] = {0};
      while (!env.done()) env.Step(keep);
      if (env.ee_bits_per_j() > best) best = env.ee_bits_per_j(), best_r = r, best_h = h;
    }
  }
  EXPECT_EQ(chosen.radius_m[0], best_r);
  EXPECT_EQ(chosen.height_m[0], best_h);
  EXPECT_NEAR(oracle_ee / best, 1.0, 1e-9);
}

TEST(OracleTest, BeatsEveryHeuristicOnTheSameTrials) {
  WorldParams w;
  w.flight.steps = 20;
  OraclePolicy oracle(w);
  Environment env(w);
  for (int e = 0; e < 4; ++e) {
    Rng rng(DeriveSeed(8, RngStream::kTrial, e));
    const Trial trial = DrawTrial(2 + e, TrialParams{}, w.flight, rng);
    double oracle_ee = 0.0;
    const EpisodeStart s = Fly(env, oracle, trial, oracle_ee);
    // The scorer agrees with the Environment.
    EXPECT_NEAR(oracle.StaticEe(trial, s.radius_m, s.height_m) / oracle_ee, 1.0, 1e-9);
    for (const std::string& name : HeuristicNames()) {
      auto h = MakeHeuristic(name, w.flight);
      double ee = 0.0;
      Fly(env, *h, trial, ee);
      EXPECT_GE(oracle_ee, ee) << name << " trial " << e;
    }
  }
}

TEST(OracleTransitTest, FliesRadiusThenHeightToTheOraclesOrbitsOneIncrementAStep) {
  WorldParams w;
  w.flight.steps = 120;  // long enough to reach any target: (r_max - r_min) / r_inc = 45 steps
  Rng rng(DeriveSeed(5, RngStream::kTrial, 0));
  const Trial trial = DrawTrial(3, TrialParams{}, w.flight, rng);
  OraclePolicy oracle(w);
  const EpisodeStart orbits = oracle.Start(trial, 1);
  OracleTransitPolicy transit(w);
  const EpisodeStart start = transit.Start(trial, 1);
  EXPECT_TRUE(start.radius_m.empty() && start.height_m.empty());  // the trial's own start
  ASSERT_EQ(transit.target_radius_m(), orbits.radius_m);
  ASSERT_EQ(transit.target_height_m(), orbits.height_m);

  Environment env(w);
  env.Reset(trial, start);
  std::vector<int> a(3);
  // UAV i needs |dr| / r_inc radius steps, then |dh| / h_inc height steps, then keeps.
  std::vector<int> radius_steps(3), height_steps(3);
  for (int i = 0; i < 3; ++i) {
    radius_steps[i] = static_cast<int>(
        std::lround(std::abs(orbits.radius_m[i] - trial.radius_m[i]) / w.flight.radius_step_m));
    height_steps[i] = static_cast<int>(
        std::lround(std::abs(orbits.height_m[i] - trial.height_m[i]) / w.flight.height_step_m));
  }
  for (int t = 0; !env.done(); ++t) {
    transit.Act(env, a);
    for (int i = 0; i < 3; ++i) {
      const bool moving_r = t < radius_steps[i];
      const bool moving_h = !moving_r && t < radius_steps[i] + height_steps[i];
      if (moving_r) {
        EXPECT_TRUE(a[i] == kRadiusUp || a[i] == kRadiusDown) << "t " << t << " uav " << i;
      } else if (moving_h) {
        EXPECT_TRUE(a[i] == kHeightUp || a[i] == kHeightDown) << "t " << t << " uav " << i;
      } else {
        EXPECT_EQ(a[i], kKeep) << "t " << t << " uav " << i;
      }
    }
    env.Step(a);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(env.radius_m()[i], orbits.radius_m[i]);
    EXPECT_DOUBLE_EQ(env.height_m()[i], orbits.height_m[i]);
  }
}

}  // namespace
}  // namespace fwuav
