#include "sim/mobility.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/environment.h"
#include "sim/trial.h"

namespace fwuav {
namespace {

TEST(MobilityTest, UsersStayInTheAreaAndMoveAtTheConfiguredSpeeds) {
  MobilityParams p;
  p.model = MobilityModel::kRandomWaypoint;
  p.speed_min_mps = 10.0;
  p.speed_max_mps = 20.0;
  p.pause_s = 0.0;
  const double area = 500.0, dt = 2.0;
  Rng rng(1);
  std::vector<double> x(200), y(200);
  for (std::size_t j = 0; j < x.size(); ++j)
    x[j] = Uniform01(rng) * area, y[j] = Uniform01(rng) * area;
  RandomWaypoint rwp;
  rwp.Reset(p, area, x, y, 42);
  int straight = 0;
  for (int step = 0; step < 300; ++step) {
    const std::vector<double> px = x, py = y;
    rwp.Advance(dt, x, y);
    for (std::size_t j = 0; j < x.size(); ++j) {
      ASSERT_GE(x[j], 0.0);
      ASSERT_LE(x[j], area);
      ASSERT_GE(y[j], 0.0);
      ASSERT_LE(y[j], area);
      const double moved = std::hypot(x[j] - px[j], y[j] - py[j]);
      // Never faster than speed_max; a step that turns at a waypoint may be shorter.
      ASSERT_LE(moved, p.speed_max_mps * dt + 1e-9);
      if (moved >= p.speed_min_mps * dt - 1e-9) ++straight;
    }
  }
  // Most steps are straight legs at a speed in [10, 20] m/s: >= 10 * 2 = 20 m per step.
  EXPECT_GT(straight, 0.9 * 300 * 200);
}

TEST(MobilityTest, PauseHoldsUsersAtTheirWaypoint) {
  MobilityParams p;
  p.model = MobilityModel::kRandomWaypoint;
  p.speed_min_mps = p.speed_max_mps = 1000.0;  // reaches any waypoint of a 100 m area in one step
  p.pause_s = 10.0;
  std::vector<double> x{50.0}, y{50.0};
  RandomWaypoint rwp;
  rwp.Reset(p, 100.0, x, y, 3);
  rwp.Advance(1.0, x, y);  // arrives, starts pausing
  const double ax = x[0], ay = y[0];
  for (int k = 0; k < 8; ++k) {
    rwp.Advance(1.0, x, y);
    EXPECT_EQ(x[0], ax);
    EXPECT_EQ(y[0], ay);
  }
}

TEST(MobilityTest, EnvironmentMovesUsersOnlyWhenMobile) {
  FlightParams f;
  Rng rng(7);
  Trial trial = DrawTrial(3, TrialParams{}, f, rng);
  trial.mobility_seed = 11;
  WorldParams still;
  Environment a(still);
  a.Reset(trial);
  const int keep[3] = {0, 0, 0};
  a.Step(keep);
  EXPECT_EQ(std::vector<double>(a.user_x_m().begin(), a.user_x_m().end()), trial.user_x_m);
  WorldParams moving;
  moving.mobility.model = MobilityModel::kRandomWaypoint;
  moving.mobility.speed_min_mps = 15.0;
  moving.mobility.speed_max_mps = 15.0;
  Environment b(moving);
  b.Reset(trial);
  b.Step(keep);
  int moved = 0;
  for (int j = 0; j < trial.users(); ++j) {
    const double d =
        std::hypot(b.user_x_m()[j] - trial.user_x_m[j], b.user_y_m()[j] - trial.user_y_m[j]);
    EXPECT_LE(d, 30.0 + 1e-9);
    moved += d > 29.0;
  }
  EXPECT_GT(moved, trial.users() * 9 / 10);
  int served = 0;
  for (int i = 0; i < 3; ++i) served += b.users_served()[i];
  EXPECT_EQ(served, trial.users());
}

}  // namespace
}  // namespace fwuav
