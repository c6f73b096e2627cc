#ifndef FWUAV_AGENTS_DIFFERENCE_REWARD_H_
#define FWUAV_AGENTS_DIFFERENCE_REWARD_H_

#include <cstdint>
#include <span>
#include <vector>

#include "sim/environment.h"

namespace fwuav {

// The counterfactual difference reward (ddqn.reward = "difference", beyond the paper):
//   D_i = (EEloc_i(s_{t+1}) - EEloc_i(s_{t+1} with UAV i's action at t replaced by keep))
//         / EEloc_i^1,
// EEloc_i = sum_k R_k / sum_k E_k over k in U_i ∪ {i}. Every other UAV and every user stay at
// their actual t+1 positions; UAV i in the counterfactual keeps r_i^t, h_i^t, v_i^t and advances
// its phase by PhaseAdvanceRad(r_i^t, v_i^t, tau) (fmod 2 pi), as Environment::Step does with
// kKeep; its energy is tau FixedWingPowerW(r_i^t, v_i^t). Associations and interference of all
// users are re-evaluated (strongest server, SINR and tau B log2(1 + SINR) as ChannelStep).
//
// Both terms of D_i are computed by one code path from the same per-user summary of the other
// UAVs (total received power, strongest and its index), with UAV i's actual or counterfactual
// received powers: a kept (or bound-clamped) action gives exactly D_i = 0.0. Cost per timestep:
// the received powers of every UAV (U x N links, like one ChannelStep) plus one counterfactual
// pass of N links and 2 N rates per UAV.

// The kinematic state of the fleet at a timestep (what the counterfactual needs of t).
struct FleetState {
  int t = 0;  // the environment's timestep when captured; 0: none
  std::vector<double> radius_m, height_m, speed_mps, phase_rad;
  void Capture(const Environment& env);
};

// EEloc_i of the actual timestep t+1 and of its counterfactual, computed by the same path.
struct LocalEePair {
  double actual = 0.0;
  double counterfactual = 0.0;
};

// Buffers reused across timesteps (Compute allocates only when the fleet or users grow).
class DifferenceReward {
 public:
  // Summarises the received powers of `env`'s current timestep (t+1) for LocalEe.
  void Summarise(const Environment& env);
  // EEloc_i actual and counterfactual for UAV `uav`, `before` the state of the previous
  // timestep; requires Summarise(env) first. Quadcopter episodes ignore actions: both terms are
  // the actual one.
  LocalEePair LocalEe(const Environment& env, const FleetState& before, int uav);
  // D_i for every UAV into out (0 where first_local_ee[i] <= 0). Calls Summarise.
  void Compute(const Environment& env, const FleetState& before,
               std::span<const double> first_local_ee, std::span<double> out);

 private:
  // Bits delivered by the neighbourhood of `uav` (marked in hood_) when UAV `uav` is received at
  // powers s[j] against the summary of the others.
  double HoodBits(const Environment& env, int uav, std::span<const double> s) const;

  std::size_t users_ = 0;
  std::vector<double> power_w_;       // [uav * users + j]: received power of user j from a UAV
  std::vector<double> total_w_;       // per user: sum over all UAVs
  std::vector<double> best_w_;        // per user: strongest, second strongest
  std::vector<double> second_w_;      //
  std::vector<std::int32_t> best_;    // their indices (-1: none)
  std::vector<std::int32_t> second_;  //
  std::vector<double> cf_w_;          // counterfactual received powers of one UAV
  std::vector<char> hood_;            // membership of U_i ∪ {i}
};

}  // namespace fwuav

#endif  // FWUAV_AGENTS_DIFFERENCE_REWARD_H_
