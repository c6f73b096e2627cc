#ifndef FWUAV_AGENTS_OBSERVER_H_
#define FWUAV_AGENTS_OBSERVER_H_

#include <cstdint>
#include <span>
#include <vector>

#include "agents/ddqn_params.h"
#include "agents/difference_reward.h"
#include "agents/state_encoder.h"
#include "sim/environment.h"
#include "util/rng.h"

namespace fwuav {

// The agents' side of model.md §7 without any learner: what each UAV observes and is rewarded, and
// the order the UAVs decide in. The DDQN policy and the Python environments share it, so that a
// Python agent sees exactly the states the C++ DDQN sees.
//
// One timestep, as DdqnPolicy drives it:
//   Measure(env);  BeginDecisions();            // EE_i^t, rewards rho_i^t, a fresh order
//   for (int i : order()) { Observe(env, i); Choose(i, action_i); }
//   EndDecisions();  env.Step(actions());
// and at the last measurement (t = T): Measure(env); BeginFinal(); Observe(env, i) for every i.
//
// The neighbour-action slots follow `communication`: kChosen shows the actions chosen earlier in
// this timestep's order (-1 before), kNone always -1, kPrevious the neighbours' actions of the
// previous timestep (-1 at t = 1), which needs no order (simultaneous moves).
class Observer {
 public:
  Observer(int uavs, int state_stack, Communication communication, DecisionOrder order,
           Reward reward = Reward::kLocalChange, ActionEncoding encoding = ActionEncoding::kScalar);

  int uavs() const { return uavs_; }
  int state_features() const { return StateFeatures(encoding_); }  // per stacked state
  int observation_size() const { return depth_ * state_features(); }

  // A new episode: seeds the decision order from DeriveSeed(episode_seed, kDecisionOrder, 0) (as
  // DdqnPolicy always has), empties the state stacks, forgets the previous actions.
  void Start(std::uint64_t episode_seed);

  // Reads EE_i^t and EEloc_i^t of the environment's current timestep and computes the rewards of
  // the decisions that led to it: rho_i^t = (EEloc_i^t - EEloc_i^{t-1}) / EEloc_i^1 (0 at t = 1).
  // With Reward::kDifference, rho_i^t = D_i of difference_reward.h instead (0 at t = 1), from the
  // fleet state kept at the previous Measure: call it once per timestep. With Reward::kTeam,
  // every agent's rho^t = (EEfleet^t - EEfleet^{t-1}) / EEfleet^1, EEfleet^t = sum_i R_i^t /
  // sum_i E_i^t: the local-change reward with the whole fleet as every UAV's neighbourhood.
  void Measure(const Environment& env);

  // Draws this timestep's decision order (a Fisher-Yates permutation with the order generator,
  // or 0..U-1 with DecisionOrder::kFixed) and marks every UAV "not chosen".
  void BeginDecisions();
  // The last measurement: every UAV "not chosen", no order drawn.
  void BeginFinal();

  // Encodes `uav`'s state now (its neighbours' actions as chosen so far) and pushes it on its
  // stack; returns the stacked observation (valid until the next Observe of this UAV).
  std::span<const float> Observe(const Environment& env, int uav);
  // The stacked observation `uav` would get from Observe now, without pushing it; once `uav` has
  // observed this timestep, the one it got.
  void Peek(const Environment& env, int uav, std::span<float> out);
  // Records `uav`'s action of this timestep (visible to later deciders under kChosen).
  void Choose(int uav, int action);
  // Ends the timestep: this timestep's actions and EEs become the previous ones.
  void EndDecisions();

  std::span<const int> order() const { return order_; }
  std::span<const int> chosen() const { return chosen_; }  // this timestep's actions, -1: none yet
  std::span<const double> rewards() const { return reward_; }
  int previous_action(int uav) const { return previous_action_[uav]; }
  std::span<const float> stack(int uav) const { return stacks_[uav].data(); }
  bool observed(int uav) const { return observed_[uav] != 0; }

 private:
  void Encode(const Environment& env, int uav);

  int uavs_;
  int depth_;
  Communication communication_;
  DecisionOrder decision_order_;
  Reward reward_kind_;
  ActionEncoding encoding_;
  Rng order_rng_;
  std::vector<int> order_, chosen_, previous_action_;
  std::vector<char> observed_;
  std::vector<double> ee_, previous_ee_, local_ee_, previous_local_ee_, first_local_ee_;
  std::vector<double> ee_change_, reward_;
  double fleet_ee_ = 0.0, previous_fleet_ee_ = 0.0, first_fleet_ee_ = 0.0;  // Reward::kTeam
  std::vector<StateStack> stacks_;
  std::vector<float> features_;
  FleetState before_;  // Reward::kDifference: the fleet at the previous measurement
  DifferenceReward difference_;
};

}  // namespace fwuav

#endif  // FWUAV_AGENTS_OBSERVER_H_
