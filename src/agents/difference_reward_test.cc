#include "agents/difference_reward.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "agents/ddqn_policy.h"
#include "agents/observer.h"
#include "agents/state_encoder.h"
#include "nn/safetensors.h"
#include "sim/kinematics.h"
#include "sim/scenario.h"
#include "sim/trial.h"

namespace fwuav {
namespace {

WorldParams World(int steps, bool mobile) {
  WorldParams w;
  w.flight.steps = steps;
  if (mobile) {
    w.mobility.model = MobilityModel::kRandomWaypoint;
    w.mobility.speed_min_mps = 5.0;
    w.mobility.speed_max_mps = 30.0;
  }
  return w;
}

// Random initial radii and heights on the action grid, so that every action has an effect.
EpisodeStart RandomStart(int uavs, const FlightParams& f, Rng& rng) {
  EpisodeStart s;
  for (int i = 0; i < uavs; ++i) {
    s.radius_m.push_back(f.radius_min_m +
                         f.radius_step_m * static_cast<double>(UniformIndex(rng, 60)));
    s.height_m.push_back(f.height_min_m +
                         f.height_step_m * static_cast<double>(UniformIndex(rng, 40)));
  }
  return s;
}

// (1) The fast D_i against a brute force: a copy of the environment at t stepped with UAV i's
// action replaced by keep, every other action unchanged, and LocalEeBitsPerJ of both. In the
// paper's world and in two sampled worlds (channel.los = sampled): there the counterfactual must
// see the environment's own draws (keyed on the trial's channel_seed and the UAV's cell), or the
// fast path and the brute force would disagree by the shadowing's dB.
TEST(DifferenceRewardTest, MatchesTheBruteForceCounterfactual) {
  double worst_d = 0.0, worst_ee = 0.0, worst_at = 0.0, smallest = 1.0;
  int compared = 0;
  const ChannelModel models[] = {ChannelModel::kPaper, ChannelModel::kAlHourani,
                                 ChannelModel::kUmaAv};
  for (ChannelModel model : models) {
    for (int uavs : {2, 7, 12}) {
      for (int trial_index = 0; trial_index < 3; ++trial_index) {
        const bool mobile = trial_index == 2;
        WorldParams w = World(8, mobile);
        w.channel.model = model;
        if (model != ChannelModel::kPaper) w.channel.los = LosMode::kSampled;
        Rng rng(DeriveSeed(100 + static_cast<std::uint64_t>(uavs), RngStream::kTrial,
                           static_cast<std::uint64_t>(trial_index)));
        Trial trial = DrawTrial(uavs, TrialParams{}, w.flight, rng);
        trial.mobility_seed = 17;
        trial.channel_seed = 901 + static_cast<std::uint64_t>(trial_index);
        Environment env(w);
        env.Reset(trial, RandomStart(uavs, w.flight, rng));
        std::vector<double> first(static_cast<std::size_t>(uavs));
        for (int i = 0; i < uavs; ++i) first[i] = LocalEeBitsPerJ(env, i);
        DifferenceReward dr;
        std::vector<double> d(static_cast<std::size_t>(uavs));
        std::vector<int> actions(static_cast<std::size_t>(uavs));
        while (!env.done()) {
          const Environment before_env = env;
          FleetState before;
          before.Capture(env);
          for (int& a : actions) a = static_cast<int>(UniformIndex(rng, kNumActions));
          env.Step(actions);
          dr.Compute(env, before, first, d);
          for (int i = 0; i < uavs; ++i) {
            Environment cf = before_env;
            std::vector<int> keep = actions;
            keep[i] = kKeep;
            cf.Step(keep);
            const double actual = LocalEeBitsPerJ(env, i);
            const double counterfactual = LocalEeBitsPerJ(cf, i);
            const double reference = (actual - counterfactual) / first[i];
            const LocalEePair pair = dr.LocalEe(env, before, i);
            // Both EEloc terms of the fast path within 1e-9 relative of the brute force's.
            EXPECT_NEAR(pair.actual, actual, 1e-9 * actual);
            EXPECT_NEAR(pair.counterfactual, counterfactual, 1e-9 * counterfactual);
            // D_i within 1e-9 relative (with a floor of 1e-9 of EEloc / EEloc^1 for D ~ 0).
            EXPECT_NEAR(d[i], reference, 1e-9 * std::max(std::abs(reference), actual / first[i]))
                << "model " << static_cast<int>(model) << " U=" << uavs << " trial " << trial_index
                << " t=" << env.t() << " uav " << i << " action " << actions[i];
            if (actions[i] == kKeep) {
              EXPECT_EQ(d[i], 0.0);
            }
            if (reference != 0.0) {
              const double rel = std::abs(d[i] - reference) / std::abs(reference);
              if (rel > worst_d) worst_d = rel, worst_at = reference;
              smallest = std::min(smallest, std::abs(reference));
              ++compared;
            }
            worst_ee =
                std::max(worst_ee, std::abs(pair.counterfactual - counterfactual) / counterfactual);
          }
        }
      }
    }
  }
  EXPECT_GT(compared, 300);  // 3 worlds
  std::printf(
      "compared %d non-zero D_i (smallest |D| %.3g): max relative error of D %.3g (at D = %.3g), "
      "of EEloc_cf %.3g\n",
      compared, smallest, worst_d, worst_at, worst_ee);
}

// (2) A kept action, or one the bounds turn into keep, gives exactly 0.0.
TEST(DifferenceRewardTest, KeepGivesExactlyZero) {
  const WorldParams w = World(6, /*mobile=*/true);
  Rng rng(5);
  Trial trial = DrawTrial(7, TrialParams{}, w.flight, rng);
  trial.mobility_seed = 3;
  Environment env(w);
  env.Reset(trial);  // r = r_min: radius-down is clamped to keep
  std::vector<double> first(7), d(7);
  for (int i = 0; i < 7; ++i) first[i] = LocalEeBitsPerJ(env, i);
  DifferenceReward dr;
  std::vector<int> actions = {kKeep, kRadiusDown, kHeightUp, kKeep, kRadiusUp, kKeep, kHeightDown};
  while (!env.done()) {
    FleetState before;
    before.Capture(env);
    env.Step(actions);
    dr.Compute(env, before, first, d);
    for (int i = 0; i < 7; ++i) {
      const bool unchanged =
          env.radius_m()[i] == before.radius_m[i] && env.height_m()[i] == before.height_m[i];
      if (unchanged) {
        EXPECT_EQ(d[i], 0.0) << "uav " << i << " t " << env.t();
      } else {
        EXPECT_NE(d[i], 0.0) << "uav " << i << " t " << env.t();
      }
    }
    std::rotate(actions.begin(), actions.begin() + 1, actions.end());
  }
  // A quadcopter ignores actions: all zero.
  env.Reset(trial, {Airframe::kQuadcopter, {}, {}});
  FleetState before;
  before.Capture(env);
  env.Step(actions);
  std::fill(d.begin(), d.end(), 1.0);
  dr.Compute(env, before, first, d);
  for (double x : d) EXPECT_EQ(x, 0.0);
}

// (3) By hand: one UAV orbiting r = 50 m at h = 100 m around the only user, which stands at the
// center-point, so that d = 50 m whatever the phase and the SINR is S / sigma^2 (no interference).
//   h = 100: theta = atan(50/100) = 26.5651 deg, mu_dB = -12 (26.5651/30)^2 = -9.40936 dB,
//            S = 10^-3.84 10^-0.940936 (50^2 + 100^2)^-1.05 = 8.26625e-10 W,
//            SINR = 1033.281, log2(1 + SINR) = 10.014413
//   h = 105: theta = 25.4633 deg, mu_dB = -8.64509 dB, S = 9.07395e-10 W,
//            SINR = 1134.244, log2(1 + SINR) = 10.148787
// Action height-up at t = 1: the energy is the same in both terms (same r and v), and EEloc^1 is
// that of h = 100, as is the counterfactual at t = 2, so
//   D = (R(105) - R(100)) / R(100) = 10.148787 / 10.014413 - 1 = 0.0134181.
TEST(DifferenceRewardTest, OneUavOverItsUserByHand) {
  const Trial trial =
      ParseScenario(R"({"area_m": 1000, "users": [[500, 500]], "uavs": [{"center": [500, 500]}]})",
                    "t", FlightParams{}, TrialParams{});
  Environment env(World(3, false));
  env.Reset(trial);
  Observer o(1, 1, Communication::kChosen, DecisionOrder::kFixed, Reward::kDifference);
  o.Start(1);
  o.Measure(env);
  EXPECT_EQ(o.rewards()[0], 0.0);
  o.BeginDecisions();
  o.Choose(0, kHeightUp);
  o.EndDecisions();
  env.Step(o.chosen());
  o.Measure(env);
  // The single-precision link kernel (6.2e-7 relative per power) bounds the agreement.
  EXPECT_NEAR(o.rewards()[0], 0.0134181, 2e-7);
}

// (5) Training with the difference reward is reproducible: same seed, same bytes.
std::vector<std::byte> TrainTwoEpisodes(std::vector<double>& rewards) {
  DdqnParams p;
  p.batch_size = 16;
  p.warmup_transitions = 16;
  p.replay_capacity = 128;
  p.reward = Reward::kDifference;
  const WorldParams w = World(12, false);
  Environment env(w);
  DdqnFleet fleet(p, 4, 9);
  DdqnPolicy policy(fleet, DdqnPolicy::Mode::kTrain);
  std::vector<int> actions(4);
  for (int episode = 0; episode < 2; ++episode) {
    Rng rng(DeriveSeed(9, RngStream::kTrial, static_cast<std::uint64_t>(episode)));
    const Trial trial = DrawTrial(4, TrialParams{}, w.flight, rng);
    env.Reset(trial, policy.Start(trial, 40 + static_cast<std::uint64_t>(episode)));
    while (!env.done()) {
      policy.Act(env, actions);
      rewards.insert(rewards.end(), policy.last_rewards().begin(), policy.last_rewards().end());
      env.Step(actions);
    }
    policy.Finish(env);
  }
  TensorMap m;
  fleet.Save(m);
  return SerializeSafetensors(m);
}

TEST(DifferenceRewardTest, TrainingIsDeterministic) {
  std::vector<double> ra, rb;
  const std::vector<std::byte> a = TrainTwoEpisodes(ra);
  const std::vector<std::byte> b = TrainTwoEpisodes(rb);
  EXPECT_EQ(a, b);
  EXPECT_EQ(ra, rb);
  EXPECT_TRUE(std::any_of(ra.begin(), ra.end(), [](double r) { return r != 0.0; }));
}

}  // namespace
}  // namespace fwuav
