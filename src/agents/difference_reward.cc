#include "agents/difference_reward.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/channel.h"
#include "model/energy.h"
#include "sim/kinematics.h"

namespace fwuav {

void FleetState::Capture(const Environment& env) {
  t = env.t();
  radius_m.assign(env.radius_m().begin(), env.radius_m().end());
  height_m.assign(env.height_m().begin(), env.height_m().end());
  speed_mps.assign(env.speed_mps().begin(), env.speed_mps().end());
  phase_rad.assign(env.phase_rad().begin(), env.phase_rad().end());
}

void DifferenceReward::Summarise(const Environment& env) {
  const std::size_t n = static_cast<std::size_t>(env.users());
  const int u = env.uavs();
  users_ = n;
  power_w_.resize(static_cast<std::size_t>(u) * n);
  total_w_.assign(n, 0.0);
  best_w_.assign(n, -1.0);
  second_w_.assign(n, -1.0);
  best_.assign(n, -1);
  second_.assign(n, -1);
  cf_w_.resize(n);
  hood_.resize(static_cast<std::size_t>(u));
  for (int k = 0; k < u; ++k) {
    const std::span<double> s(&power_w_[static_cast<std::size_t>(k) * n], n);
    ReceivedPowersW(env.params().channel, env.user_x_m(), env.user_y_m(), env.x_m()[k],
                    env.y_m()[k], env.height_m()[k], s);
    for (std::size_t j = 0; j < n; ++j) {
      total_w_[j] += s[j];
      // In index order with strict comparisons: ties go to the lower index, as in ChannelStep.
      if (s[j] > best_w_[j]) {
        second_w_[j] = best_w_[j];
        second_[j] = best_[j];
        best_w_[j] = s[j];
        best_[j] = k;
      } else if (s[j] > second_w_[j]) {
        second_w_[j] = s[j];
        second_[j] = k;
      }
    }
  }
}

double DifferenceReward::HoodBits(const Environment& env, int uav,
                                  std::span<const double> s) const {
  const ChannelParams& channel = env.params().channel;
  const double tau = env.params().flight.timestep_s;
  const double* own = &power_w_[static_cast<std::size_t>(uav) * users_];
  double bits = 0.0;
  for (std::size_t j = 0; j < users_; ++j) {
    // The other UAVs at user j: their strongest (index `other`, -1 if none) and their total.
    const bool uav_is_best = best_[j] == uav;
    const double other_w = uav_is_best ? second_w_[j] : best_w_[j];
    const int other = uav_is_best ? second_[j] : best_[j];
    const double others_total_w = total_w_[j] - own[j];
    const bool served = s[j] > other_w || (s[j] == other_w && uav < other);
    const int server = served ? uav : other;
    if (!hood_[server]) continue;
    const double serving_w = served ? s[j] : other_w;
    const double interference_w = served ? others_total_w : others_total_w - other_w + s[j];
    bits += ThroughputBits(Sinr(serving_w, interference_w, channel), tau, channel);
  }
  return bits;
}

LocalEePair DifferenceReward::LocalEe(const Environment& env, const FleetState& before, int uav) {
  const std::vector<int>& neighbours = env.trial().neighbours[uav];
  std::fill(hood_.begin(), hood_.end(), 0);
  hood_[uav] = 1;
  double others_j = 0.0;
  for (int k : neighbours) {
    hood_[k] = 1;
    others_j += env.energy_j()[k];
  }
  const double actual =
      HoodBits(env, uav, {&power_w_[static_cast<std::size_t>(uav) * users_], users_}) /
      (others_j + env.energy_j()[uav]);
  if (env.airframe() == Airframe::kQuadcopter) return {actual, actual};  // actions are ignored

  // UAV `uav` as Environment::Step moves it with kKeep: radius, height and speed of t, phase
  // advanced with them.
  const WorldParams& w = env.params();
  const double tau = w.flight.timestep_s;
  const double r = before.radius_m[uav];
  const double v = before.speed_mps[uav];
  const double phase =
      std::fmod(before.phase_rad[uav] + PhaseAdvanceRad(r, v, tau), 2.0 * std::numbers::pi);
  const double x = env.trial().center_x_m[uav] + r * std::cos(phase);
  const double y = env.trial().center_y_m[uav] + r * std::sin(phase);
  ReceivedPowersW(w.channel, env.user_x_m(), env.user_y_m(), x, y, before.height_m[uav], cf_w_);
  const double energy_j = tau * FixedWingPowerW(r, v, w.fixed_wing);
  return {actual, HoodBits(env, uav, cf_w_) / (others_j + energy_j)};
}

void DifferenceReward::Compute(const Environment& env, const FleetState& before,
                               std::span<const double> first_local_ee, std::span<double> out) {
  const auto u = static_cast<std::size_t>(env.uavs());
  if (before.t + 1 != env.t() || before.radius_m.size() != u) {
    throw std::logic_error("difference reward: needs the fleet state of timestep " +
                           std::to_string(env.t() - 1) + ", has that of " +
                           std::to_string(before.t) + " (one measurement per timestep)");
  }
  if (env.airframe() == Airframe::kQuadcopter) {
    std::fill(out.begin(), out.end(), 0.0);  // actions are ignored: the counterfactual is actual
    return;
  }
  Summarise(env);
  for (int i = 0; i < env.uavs(); ++i) {
    const LocalEePair ee = LocalEe(env, before, i);
    out[i] = first_local_ee[i] > 0.0 ? (ee.actual - ee.counterfactual) / first_local_ee[i] : 0.0;
  }
}

}  // namespace fwuav
