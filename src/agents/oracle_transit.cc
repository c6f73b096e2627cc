#include "agents/oracle_transit.h"

#include <algorithm>

#include "sim/kinematics.h"

namespace fwuav {

OracleTransitPolicy::OracleTransitPolicy(const WorldParams& world, const OracleParams& params,
                                         std::shared_ptr<OracleSearchCache> cache)
    : flight_(world.flight), oracle_(world, params, std::move(cache)) {}

EpisodeStart OracleTransitPolicy::Start(const Trial& trial, std::uint64_t episode_seed) {
  const EpisodeStart orbits = oracle_.Start(trial, episode_seed);
  target_radius_m_ = orbits.radius_m;
  target_height_m_ = orbits.height_m;
  return {Airframe::kFixedWing, {}, {}};  // the trial's own start, as every other strategy
}

void OracleTransitPolicy::Act(const Environment& env, std::span<int> actions) {
  // The targets lie on the action grid (r_min + k r_inc, h_0 + k h_inc), so a UAV reaches them
  // exactly; half an increment of slack absorbs rounding of the accumulated steps.
  const double half_r = 0.5 * flight_.radius_step_m, half_h = 0.5 * flight_.height_step_m;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const double dr = target_radius_m_[i] - env.radius_m()[i];
    const double dh = target_height_m_[i] - env.height_m()[i];
    if (dr > half_r) {
      actions[i] = kRadiusUp;
    } else if (dr < -half_r) {
      actions[i] = kRadiusDown;
    } else if (dh > half_h) {
      actions[i] = kHeightUp;
    } else if (dh < -half_h) {
      actions[i] = kHeightDown;
    } else {
      actions[i] = kKeep;
    }
  }
}

}  // namespace fwuav
