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

namespace {

// Writes `action` (-1: none) into the action slot at `slot` of the given encoding.
void EncodeAction(int action, ActionEncoding encoding, float* slot) {
  if (encoding == ActionEncoding::kScalar) {
    *slot = action < 0 ? kNoAction : static_cast<float>(action) / 4.0f;
    return;
  }
  std::fill(slot, slot + kNumActions, 0.0f);
  if (action >= 0) slot[action] = 1.0f;
}

}  // namespace

void EncodeState(const Environment& env, int uav, double ee_change, int previous_action,
                 std::span<const int> chosen, bool communication, std::span<float> out,
                 ActionEncoding encoding) {
  const FlightParams& f = env.params().flight;
  const double c_x = env.trial().center_x_m[uav];
  const double c_y = env.trial().center_y_m[uav];
  const int action_features = ActionFeatures(encoding);
  const int distances = 3 + action_features;         // first distance feature
  const int actions = distances + kStateNeighbours;  // first neighbour-action feature
  out[0] = static_cast<float>(env.radius_m()[uav] / f.radius_max_m);
  out[1] = static_cast<float>(env.height_m()[uav] / f.height_max_m);
  out[2] = static_cast<float>(ee_change);
  EncodeAction(previous_action, encoding, out.data() + 3);
  std::fill(out.begin() + distances, out.begin() + actions, 0.0f);
  for (int s = 0; s < kStateNeighbours; ++s) {
    EncodeAction(-1, encoding, out.data() + actions + s * action_features);
  }
  const std::vector<int>& nb = env.trial().neighbours[uav];
  const int count = std::min<int>(static_cast<int>(nb.size()), kStateNeighbours);
  for (int s = 0; s < count; ++s) {
    const int k = nb[s];
    out[distances + s] = static_cast<float>(std::hypot(env.x_m()[k] - c_x, env.y_m()[k] - c_y) /
                                            (2.0 * f.radius_max_m));
    if (communication && chosen[k] >= 0) {
      EncodeAction(chosen[k], encoding, out.data() + actions + s * action_features);
    }
  }
}

void StateStack::Push(std::span<const float> state) {
  // Shift older entries one slot back (newest first), then write the new one in front.
  std::copy_backward(data_.begin(), data_.end() - features_, data_.end());
  std::copy(state.begin(), state.end(), data_.begin());
  if (size_ == 0) {
    for (int d = 1; d < depth_; ++d) {
      std::copy(state.begin(), state.end(), data_.begin() + d * features_);
    }
  }
  size_ = std::min(size_ + 1, depth_);
}

}  // namespace fwuav
