#include "model/antenna.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fwuav {

double OffVerticalAngleDeg(double horizontal_distance_m, double height_m) {
  return std::atan(horizontal_distance_m / height_m) * (180.0 / std::numbers::pi);
}

double AntennaGainDb(double off_vertical_deg, const ChannelParams& params) {
  const double x = off_vertical_deg / params.beamwidth_deg;
  return -std::min(params.gain_floor_db, params.gain_slope_db * x * x);
}

double LinearFromDb(double db) { return std::pow(10.0, db / 10.0); }

}  // namespace fwuav
