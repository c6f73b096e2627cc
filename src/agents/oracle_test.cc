#include "agents/oracle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "agents/heuristics.h"
#include "agents/oracle_transit.h"
#include "model/channel.h"
#include "model/energy.h"
#include "sim/kinematics.h"
#include "sim/trial.h"

namespace fwuav {
namespace {

// A quarter of the default user density: the oracle's search costs T * N per candidate, and these
// tests also run under the sanitizers; ~12 users per UAV still give every UAV users to serve.
TrialParams SparseUsers() {
  TrialParams p;
  p.user_density_per_km2 = 2.5;
  return p;
}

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

// In the paper's world and in two sampled worlds (channel.los = sampled), where the oracle is
// clairvoyant only if its scorer sees the environment's draws (the trial's channel_seed).
TEST(OracleTest, OneUavChoiceMatchesExhaustiveSearchOnTheRealEnvironment) {
  for (ChannelModel model :
       {ChannelModel::kPaper, ChannelModel::kAlHourani, ChannelModel::kUmaAv}) {
    WorldParams w;
    w.flight.steps = 6;
    w.channel.model = model;
    if (model != ChannelModel::kPaper) w.channel.los = LosMode::kSampled;
    Rng rng(DeriveSeed(4, RngStream::kTrial, 0));
    TrialParams tp;
    Trial trial = DrawTrial(1, tp, w.flight, rng);
    trial.channel_seed = 77;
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
    EXPECT_EQ(chosen.radius_m[0], best_r) << static_cast<int>(model);
    EXPECT_EQ(chosen.height_m[0], best_h) << static_cast<int>(model);
    EXPECT_NEAR(oracle_ee / best, 1.0, 1e-9) << static_cast<int>(model);
  }
}

TEST(OracleTest, BeatsEveryHeuristicOnTheSameTrials) {
  WorldParams w;
  w.flight.steps = 20;
  OraclePolicy oracle(w);
  Environment env(w);
  for (int e = 0; e < 4; ++e) {
    Rng rng(DeriveSeed(8, RngStream::kTrial, e));
    const Trial trial = DrawTrial(2 + e, SparseUsers(), w.flight, rng);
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

// Every grid value `stride` apart, the last one included (the oracle's coarse grid).
std::vector<double> Coarse(const std::vector<double>& grid, int stride) {
  std::vector<double> out;
  for (std::size_t k = 0; k < grid.size(); k += stride) out.push_back(grid[k]);
  if (out.back() != grid.back()) out.push_back(grid.back());
  return out;
}

// The best EE_tot of two UAVs on static orbits over the joint coarse grid (50 m x 20 m: every
// pair of the 20 x 15 candidates of each UAV, 90 000 configurations), by brute force: each
// candidate's received powers at every user and timestep once, then every pair's bits.
double ExhaustiveCoarseEe(const WorldParams& w, OraclePolicy& oracle, const Trial& trial,
                          std::vector<double>& best_r, std::vector<double>& best_h) {
  const int steps = w.flight.steps;
  const std::size_t n = static_cast<std::size_t>(trial.users());
  struct Candidate {
    double r, h, power_w;
    std::vector<double> s;  // [t * n + j]
  };
  std::vector<Candidate> cand[2];
  const std::vector<double> radii = Coarse(oracle.RadiusGrid(trial), 5);
  for (int i = 0; i < 2; ++i) {
    for (double r : radii) {
      for (double h : Coarse(oracle.HeightGrid(trial, i), 4)) {
        Candidate c{r, h, OptimalOrbitPowerW(r, w.fixed_wing), std::vector<double>(steps * n)};
        const double dphi =
            PhaseAdvanceRad(r, OptimalSpeedMps(r, w.fixed_wing), w.flight.timestep_s);
        double phase = trial.phase_rad[i];
        for (int t = 0; t < steps; ++t) {
          ReceivedPowersW(w.channel, trial.user_x_m, trial.user_y_m,
                          trial.center_x_m[i] + r * std::cos(phase),
                          trial.center_y_m[i] + r * std::sin(phase), h, std::span(&c.s[t * n], n));
          phase = std::fmod(phase + dphi, 2.0 * std::numbers::pi);
        }
        cand[i].push_back(std::move(c));
      }
    }
  }
  double best = -1.0;
  for (const Candidate& a : cand[0]) {
    for (const Candidate& b : cand[1]) {
      double bits = 0.0;
      for (int t = 0; t < steps; ++t) {
        const std::span<const double> sb(&b.s[t * n], n);
        bits += StepBitsWithCandidate(w.channel, w.flight.timestep_s, std::span(&a.s[t * n], n), sb,
                                      sb);
      }
      const double ee = bits / ((a.power_w + b.power_w) * w.flight.timestep_s * steps);
      if (ee > best) best = ee, best_r = {a.r, b.r}, best_h = {a.h, b.h};
    }
  }
  return best;
}

// No pair of coarse-grid orbits beats the oracle's choice at U = 2 (the oracle also searches
// the fine grid, so it may find more); the brute force is checked against the oracle's own
// scorer. Four fixed trials, T = 6.
TEST(OracleTest, ExhaustiveJointCoarseSearchDoesNotBeatTheOracleAtTwoUavs) {
  WorldParams w;
  w.flight.steps = 6;
  OraclePolicy oracle(w);
  for (int e = 0; e < 4; ++e) {
    Rng rng(DeriveSeed(21, RngStream::kTrial, e));
    const Trial trial = DrawTrial(2, SparseUsers(), w.flight, rng);
    std::vector<double> r, h;
    const double exhaustive = ExhaustiveCoarseEe(w, oracle, trial, r, h);
    EXPECT_NEAR(oracle.StaticEe(trial, r, h) / exhaustive, 1.0, 1e-9) << "trial " << e;
    const EpisodeStart chosen = oracle.Start(trial, 1);
    const double found = oracle.StaticEe(trial, chosen.radius_m, chosen.height_m);
    EXPECT_GE(found, exhaustive * (1.0 - 1e-12)) << "trial " << e;
  }
}

// More search never loses: the best end point over more starts, or after more rounds, is at
// least as good (every start's ascent only climbs, and the fixed starts are always among them);
// the random starts are reproducible from the episode seed.
TEST(OracleTest, MoreRestartsAndRoundsNeverLoseAndRepeatFromTheSeed) {
  WorldParams w;
  w.flight.steps = 6;
  OracleParams one_round;
  one_round.rounds = 1;
  OracleParams restarts;
  restarts.restarts = 3;
  OracleParams climb = restarts;
  climb.refine = OracleRefine::kClimb;
  OraclePolicy base(w), short_search(w, one_round), wide(w, restarts), climbing(w, climb);
  for (int e = 0; e < 2; ++e) {
    Rng rng(DeriveSeed(9, RngStream::kTrial, e));
    const Trial trial = DrawTrial(3, SparseUsers(), w.flight, rng);
    auto ee = [&](OraclePolicy& p, std::uint64_t seed) {
      const EpisodeStart s = p.Start(trial, seed);
      return p.StaticEe(trial, s.radius_m, s.height_m);
    };
    const double b = ee(base, 7);
    EXPECT_LE(ee(short_search, 7), b * (1.0 + 1e-12)) << "trial " << e;
    EXPECT_GE(ee(wide, 7), b * (1.0 - 1e-12)) << "trial " << e;
    EXPECT_EQ(wide.Start(trial, 7).radius_m, wide.Start(trial, 7).radius_m);
    EXPECT_GT(ee(climbing, 7), 0.0);
  }
}

TEST(OracleTest, SharedCacheReturnsTheSearchOfTheSameTrialAndSeedOnly) {
  WorldParams w;
  w.flight.steps = 6;
  auto cache = std::make_shared<OracleSearchCache>();
  OraclePolicy cached(w, {}, cache), fresh(w);
  OracleTransitPolicy transit(w, {}, cache);
  Rng rng(DeriveSeed(11, RngStream::kTrial, 0));
  const Trial a = DrawTrial(3, SparseUsers(), w.flight, rng);
  const Trial b = DrawTrial(3, SparseUsers(), w.flight, rng);
  EXPECT_FALSE(cache->Find(a, 1).has_value());
  const EpisodeStart s = cached.Start(a, 1);
  const std::optional<EpisodeStart> hit = cache->Find(a, 1);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->radius_m, s.radius_m);
  EXPECT_EQ(hit->height_m, s.height_m);
  EXPECT_FALSE(cache->Find(a, 2).has_value());  // another episode seed: another search
  EXPECT_FALSE(cache->Find(b, 1).has_value());  // another trial
  // oracle-transit flies to the cached orbits, which are the uncached search's.
  transit.Start(a, 1);
  EXPECT_EQ(transit.target_radius_m(), fresh.Start(a, 1).radius_m);
  EXPECT_EQ(transit.target_height_m(), fresh.Start(a, 1).height_m);
  // A trial differing in one user's position is not a hit.
  Trial moved = a;
  moved.user_x_m[0] += 1.0;
  EXPECT_FALSE(cache->Find(moved, 1).has_value());
}

TEST(OracleTransitTest, FliesRadiusThenHeightToTheOraclesOrbitsOneIncrementAStep) {
  WorldParams w;
  w.flight.steps = 120;  // long enough to reach any target: (r_max - r_min) / r_inc = 45 steps
  Rng rng(DeriveSeed(5, RngStream::kTrial, 0));
  const Trial trial = DrawTrial(3, SparseUsers(), w.flight, rng);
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
