#include "agents/state_encoder.h"

#include <algorithm>
#include <cmath>

namespace fwuav {

double UavEeBitsPerJ(const Environment& env, int uav) {
  return env.throughput_bits()[uav] / env.energy_j()[uav];
}

double LocalEeBitsPerJ(const Environment& env, int uav) {
  double bits = env.throughput_bits()[uav];
  double joules = env.energy_j()[uav];
  for (int k : env.trial().neighbours[uav]) {
    bits += env.throughput_bits()[k];
    joules += env.energy_j()[k];
  }
  return bits / joules;
}

void EncodeState(const Environment& env, int uav, double ee_change, int previous_action,
                 std::span<const int> chosen, bool communication, std::span<float> out) {
  const FlightParams& f = env.params().flight;
  const double c_x = env.trial().center_x_m[uav];
  const double c_y = env.trial().center_y_m[uav];
  out[0] = static_cast<float>(env.radius_m()[uav] / f.radius_max_m);
  out[1] = static_cast<float>(env.height_m()[uav] / f.height_max_m);
  out[2] = static_cast<float>(ee_change);
  out[3] = previous_action < 0 ? kNoAction : static_cast<float>(previous_action) / 4.0f;
  std::fill(out.begin() + 4, out.begin() + 4 + kStateNeighbours, 0.0f);
  std::fill(out.begin() + 4 + kStateNeighbours, out.begin() + kStateFeatures, kNoAction);
  const std::vector<int>& nb = env.trial().neighbours[uav];
  const int count = std::min<int>(static_cast<int>(nb.size()), kStateNeighbours);
  for (int s = 0; s < count; ++s) {
    const int k = nb[s];
    out[4 + s] = static_cast<float>(std::hypot(env.x_m()[k] - c_x, env.y_m()[k] - c_y) /
                                    (2.0 * f.radius_max_m));
    if (communication && chosen[k] >= 0) {
      out[4 + kStateNeighbours + s] = static_cast<float>(chosen[k]) / 4.0f;
    }
  }
}

void StateStack::Push(std::span<const float> state) {
  // Shift older entries one slot back (newest first), then write the new one in front.
  std::copy_backward(data_.begin(), data_.end() - kStateFeatures, data_.end());
  std::copy(state.begin(), state.end(), data_.begin());
  if (size_ == 0) {
    for (int d = 1; d < depth_; ++d) {
      std::copy(state.begin(), state.end(), data_.begin() + d * kStateFeatures);
    }
  }
  size_ = std::min(size_ + 1, depth_);
}

}  // namespace fwuav
