#include "sim/environment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "sim/kinematics.h"
#include "sim/scenario.h"

namespace fwuav {
namespace {

// Two UAVs, two users, each user directly below one UAV at t = 1 (model.md defaults):
//   A: center (500, 500), phase 0, r = 50  -> position (550, 500), h = 100
//   B: center (2000, 500), phase pi/2       -> position (2000, 550), h = 100
//   user 1 at (550, 500), user 2 at (2000, 550).
// User 1: S_A = p c (1e4)^-1.05 = 9.120108e-9 W (boresight, 0 dB); B is d = hypot(1450, 50) =
//   1450.862 m away, gain floor -20 dB: S_B = 1.44544e-4 * 0.01 * (1450.862^2 + 1e4)^-1.05
//   = 3.299317e-13 W. SINR = 9.120108e-9 / (3.299317e-13 + 8e-13) = 8071.380,
//   bits = 2 s * 20 MHz * log2(8072.380) = 5.191511e8. By symmetry user 2 gets the same from B.
// Energy per UAV: tau * P(50) = 2 * 182.6142 = 365.2285 J.
Trial TwoUavTrial() {
  return ParseScenario(R"({"area_m": 3000, "users": [[550, 500], [2000, 550]],
      "uavs": [{"center": [500, 500]}, {"center": [2000, 500], "phase_rad": 1.5707963267948966}]})",
                       "test", FlightParams{}, TrialParams{});
}

TEST(EnvironmentTest, ResetMeasuresTheFirstTimestep) {
  Environment env(WorldParams{});
  env.Reset(TwoUavTrial());
  EXPECT_EQ(env.t(), 1);
  EXPECT_FALSE(env.done());
  EXPECT_NEAR(env.x_m()[0], 550.0, 1e-9);
  EXPECT_NEAR(env.y_m()[1], 550.0, 1e-9);
  EXPECT_NEAR(env.speed_mps()[0], 16.42807330152962, 1e-9);
  EXPECT_EQ(env.users_served()[0], 1);
  EXPECT_EQ(env.users_served()[1], 1);
  // 1e-6: the channel kernel's per-link powers are single precision (src/model/channel_kernel.cc).
  EXPECT_NEAR(env.throughput_bits()[0] / 519151134.15280956, 1.0, 1e-6);
  EXPECT_NEAR(env.throughput_bits()[1] / 519151134.15280956, 1.0, 1e-6);
  EXPECT_NEAR(env.energy_j()[0], 365.22846531500073, 1e-9);
  EXPECT_NEAR(env.ee_bits_per_j() / (519151134.15280956 / 365.22846531500073), 1.0, 1e-6);
}

// The channel selection of WorldParams::channel reaches the measurement (model.md §11): each
// UAV's bits are the scalar reference's at the environment's positions.
TEST(EnvironmentTest, MeasuresWithTheSelectedChannelModel) {
  for (ChannelModel model :
       {ChannelModel::kAlHourani, ChannelModel::kUmaAv, ChannelModel::kUmiAv}) {
    for (LosMode los : {LosMode::kDbMean, LosMode::kPowerMean}) {
      WorldParams world;
      world.channel.model = model;
      world.channel.los = los;
      Environment env(world);
      env.Reset(TwoUavTrial());
      for (int j = 0; j < 2; ++j) {
        double s[2];
        for (int i = 0; i < 2; ++i) {
          s[i] = ReceivedPowerW(
              std::hypot(env.user_x_m()[j] - env.x_m()[i], env.user_y_m()[j] - env.y_m()[i]),
              env.height_m()[i], world.channel);
        }
        const int own = j;  // each user is below its own UAV
        ASSERT_EQ(env.serving_uav()[j], own);
        const double bits = ThroughputBits(Sinr(s[own], s[1 - own], world.channel),
                                           world.flight.timestep_s, world.channel);
        // 8e-6: twice the §11 mean kernels' 4e-6 per power (channel_models_test.cc), via the
        // SINR.
        EXPECT_NEAR(env.throughput_bits()[own] / bits, 1.0, 8e-6)
            << static_cast<int>(model) << " " << static_cast<int>(los);
      }
    }
  }
}

// channel.los = sampled: the environment keys the draws with the trial's channel_seed, so each
// UAV's bits are the scalar reference's (SampledReceivedPowerW with that seed); another seed is
// another realisation.
TEST(EnvironmentTest, SampledChannelUsesTheTrialsSeed) {
  for (ChannelModel model :
       {ChannelModel::kAlHourani, ChannelModel::kUmaAv, ChannelModel::kUmiAv}) {
    WorldParams world;
    world.channel.model = model;
    world.channel.los = LosMode::kSampled;
    Environment env(world);
    Trial trial = TwoUavTrial();
    trial.channel_seed = 12345;
    env.Reset(trial);
    EXPECT_EQ(env.params().channel.channel_seed, 12345u);
    ChannelParams keyed = world.channel;
    keyed.channel_seed = trial.channel_seed;
    double expected[2] = {0.0, 0.0};
    for (int j = 0; j < 2; ++j) {
      double s[2];
      for (int i = 0; i < 2; ++i) {
        s[i] =
            SampledReceivedPowerW(keyed, static_cast<std::uint32_t>(j), env.user_x_m()[j],
                                  env.user_y_m()[j], env.x_m()[i], env.y_m()[i], env.height_m()[i]);
      }
      const int own = s[1] > s[0] ? 1 : 0;
      EXPECT_EQ(env.serving_uav()[j], own) << static_cast<int>(model);
      expected[own] +=
          ThroughputBits(Sinr(s[own], s[1 - own], keyed), world.flight.timestep_s, keyed);
    }
    for (int i = 0; i < 2; ++i) {
      // 4e-8: twice the sampled kernels' 2e-8 per power (channel_draws_test.cc).
      EXPECT_NEAR(env.throughput_bits()[i], expected[i], 4e-8 * expected[i])
          << static_cast<int>(model) << " " << i;
    }
  }
}

TEST(EnvironmentTest, StepAppliesActionsThenMovesAlongTheOrbit) {
  // A takes radius +10 m: r = 60, v*(60) = 17.82231 m/s, phase += 17.82231 * 2 / 60 = 0.594077,
  //   position (500 + 60 cos 0.594077, 500 + 60 sin 0.594077) = (549.7199, 533.5846),
  //   energy 2 * P(60) = 336.6567 J.
  // B keeps: phase pi/2 + 16.42807 * 2 / 50 = 2.228167: position (1969.4579, 539.5876).
  Environment env(WorldParams{});
  env.Reset(TwoUavTrial());
  const int actions[2] = {kRadiusUp, kKeep};
  env.Step(actions);
  EXPECT_EQ(env.t(), 2);
  EXPECT_DOUBLE_EQ(env.radius_m()[0], 60.0);
  EXPECT_NEAR(env.speed_mps()[0], 17.822309587199364, 1e-9);
  EXPECT_NEAR(env.x_m()[0], 549.7199301972074, 1e-9);
  EXPECT_NEAR(env.y_m()[0], 533.5846474030147, 1e-9);
  EXPECT_NEAR(env.x_m()[1], 1969.4579271876921, 1e-9);
  EXPECT_NEAR(env.y_m()[1], 539.58764691577, 1e-9);
  EXPECT_NEAR(env.energy_j()[0], 336.6567038151677, 1e-9);
  EXPECT_NEAR(env.total_energy_j(), 2 * 365.22846531500073 + 336.6567038151677 + 365.22846531500073,
              1e-9);
}

TEST(EnvironmentTest, EpisodeHasStepsMeasurementsAndThenIsDone) {
  WorldParams p;
  p.flight.steps = 5;
  Environment env(p);
  env.Reset(TwoUavTrial());
  const int keep[2] = {kKeep, kKeep};
  for (int k = 0; k < 4; ++k) env.Step(keep);
  EXPECT_TRUE(env.done());
  EXPECT_EQ(env.t(), 5);
  EXPECT_NEAR(env.total_energy_j(), 10 * 365.22846531500073, 1e-6);
  EXPECT_THROW(env.Step(keep), std::logic_error);
}

TEST(EnvironmentTest, QuadcopterHoversAboveItsCenter) {
  Environment env(WorldParams{});
  env.Reset(TwoUavTrial(), {Airframe::kQuadcopter, {}, {}});
  const int up[2] = {kRadiusUp, kHeightUp};
  env.Step(up);
  EXPECT_DOUBLE_EQ(env.x_m()[0], 500.0);
  EXPECT_DOUBLE_EQ(env.y_m()[1], 500.0);
  EXPECT_DOUBLE_EQ(env.height_m()[1], 100.0);
  EXPECT_NEAR(env.energy_j()[0], 2 * 699.3767, 2e-3);  // tau * P_hover
}

TEST(EnvironmentTest, RejectsInconsistentTrials) {
  Environment env(WorldParams{});
  Trial t = TwoUavTrial();
  t.height_m[0] = 10.0;  // below h_min = 20
  EXPECT_THROW(env.Reset(t), std::invalid_argument);
  t = TwoUavTrial();
  t.user_x_m.clear();
  t.user_y_m.clear();
  EXPECT_THROW(env.Reset(t), std::invalid_argument);
}

}  // namespace
}  // namespace fwuav
