#include "agents/oracle.h"

#include <gtest/gtest.h>

#include "agents/heuristics.h"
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

}  // namespace
}  // namespace fwuav
