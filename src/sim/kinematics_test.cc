#include "sim/kinematics.h"

#include <gtest/gtest.h>

namespace fwuav {
namespace {

TEST(KinematicsTest, ActionsChangeRadiusAndHeightByIncrements) {
  const FlightParams f;  // r_inc = 10 m, h_inc = 5 m
  const OrbitShape s{100.0, 100.0};
  EXPECT_DOUBLE_EQ(ApplyAction(s, kKeep, f).radius_m, 100.0);
  EXPECT_DOUBLE_EQ(ApplyAction(s, kRadiusUp, f).radius_m, 110.0);
  EXPECT_DOUBLE_EQ(ApplyAction(s, kRadiusDown, f).radius_m, 90.0);
  EXPECT_DOUBLE_EQ(ApplyAction(s, kHeightUp, f).height_m, 105.0);
  EXPECT_DOUBLE_EQ(ApplyAction(s, kHeightDown, f).height_m, 95.0);
  EXPECT_DOUBLE_EQ(ApplyAction(s, kHeightDown, f).radius_m, 100.0);
}

TEST(KinematicsTest, ActionsLeavingBoundsChangeNothing) {
  const FlightParams f;  // r in [50, 1000], h in [20, 300]
  EXPECT_DOUBLE_EQ(ApplyAction({50.0, 20.0}, kRadiusDown, f).radius_m, 50.0);
  EXPECT_DOUBLE_EQ(ApplyAction({50.0, 20.0}, kHeightDown, f).height_m, 20.0);
  EXPECT_DOUBLE_EQ(ApplyAction({1000.0, 300.0}, kRadiusUp, f).radius_m, 1000.0);
  EXPECT_DOUBLE_EQ(ApplyAction({1000.0, 300.0}, kHeightUp, f).height_m, 300.0);
  // 995 + 10 would leave [50, 1000]: unchanged, not clamped to 1000.
  EXPECT_DOUBLE_EQ(ApplyAction({995.0, 100.0}, kRadiusUp, f).radius_m, 995.0);
  EXPECT_FALSE(ActionStaysInBounds({995.0, 100.0}, kRadiusUp, f));
  EXPECT_TRUE(ActionStaysInBounds({990.0, 100.0}, kRadiusUp, f));
  EXPECT_TRUE(ActionStaysInBounds({50.0, 20.0}, kKeep, f));
}

TEST(KinematicsTest, PhaseAdvanceIsArcLengthOverRadius) {
  // v = 16.428 m/s, tau = 2 s, r = 50 m: 32.856 m of arc = 0.65712 rad.
  EXPECT_NEAR(PhaseAdvanceRad(50.0, 16.428, 2.0), 0.65712, 1e-12);
}

}  // namespace
}  // namespace fwuav
