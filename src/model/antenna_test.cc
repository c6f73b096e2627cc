#include "model/antenna.h"

#include <gtest/gtest.h>

namespace fwuav {
namespace {

TEST(AntennaTest, GainAtBoresightIsZeroDb) {
  // theta = 0: -min(20, 12 * (0/30)^2) = 0 dB.
  EXPECT_DOUBLE_EQ(AntennaGainDb(0.0, ChannelParams{}), 0.0);
}

TEST(AntennaTest, GainAtHalfBeamwidthIsMinusThreeDb) {
  // theta = 15 deg: -12 * (15/30)^2 = -12 * 0.25 = -3 dB (half power at eta/2).
  EXPECT_NEAR(AntennaGainDb(15.0, ChannelParams{}), -3.0, 1e-12);
}

TEST(AntennaTest, GainFloorsAtMinusTwentyDb) {
  // theta = 40 deg: 12 * (40/30)^2 = 21.33 > 20, so -20 dB.
  EXPECT_DOUBLE_EQ(AntennaGainDb(40.0, ChannelParams{}), -20.0);
  // Just inside the floor: theta = 35 deg: -12 * (35/30)^2 = -16.3333 dB.
  EXPECT_NEAR(AntennaGainDb(35.0, ChannelParams{}), -16.333333333333, 1e-9);
}

TEST(AntennaTest, OffVerticalAngleIsAtanOfDistanceOverHeight) {
  // d = h: atan(1) = 45 deg; d = 50, h = 100: atan(0.5) = 26.56505117707799 deg.
  EXPECT_NEAR(OffVerticalAngleDeg(100.0, 100.0), 45.0, 1e-12);
  EXPECT_NEAR(OffVerticalAngleDeg(50.0, 100.0), 26.56505117707799, 1e-12);
  EXPECT_DOUBLE_EQ(OffVerticalAngleDeg(0.0, 100.0), 0.0);
}

TEST(AntennaTest, LinearFromDb) {
  EXPECT_NEAR(LinearFromDb(-3.0), 0.501187233627272, 1e-14);
  EXPECT_NEAR(LinearFromDb(-38.4), 1.445439770745928e-4, 1e-18);
}

}  // namespace
}  // namespace fwuav
