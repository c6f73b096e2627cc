#include "model/channel.h"

#include <cmath>

#include "model/antenna.h"

namespace fwuav {

double ReceivedPowerW(double horizontal_distance_m, double height_m, const ChannelParams& params) {
  const double d = horizontal_distance_m;
  const double h = height_m;
  const double gain = LinearFromDb(AntennaGainDb(OffVerticalAngleDeg(d, h), params));
  return params.tx_power_w * LinearFromDb(params.near_field_loss_db) * gain *
         std::pow(d * d + h * h, -params.pathloss_exponent / 2.0);
}

double Sinr(double serving_w, double interference_w, const ChannelParams& params) {
  return serving_w / (interference_w + params.noise_power_w);
}

double ThroughputBits(double sinr, double timestep_s, const ChannelParams& params) {
  return timestep_s * params.bandwidth_hz * std::log2(1.0 + sinr);
}

void LinkWorkspace::Resize(std::size_t users) {
  best_w.resize(users);
  total_w.resize(users);
  bits.resize(users);
  serving.resize(users);
}

}  // namespace fwuav
