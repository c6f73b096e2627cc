#include "agents/observer.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fwuav {

Observer::Observer(int uavs, int state_stack, Communication communication, DecisionOrder order,
                   Reward reward, ActionEncoding encoding)
    : uavs_(uavs),
      depth_(state_stack),
      communication_(communication),
      decision_order_(order),
      reward_kind_(reward),
      encoding_(encoding) {
  if (uavs < 1 || state_stack < 1) {
    throw std::invalid_argument("observer: needs uavs >= 1 and state_stack >= 1, got " +
                                std::to_string(uavs) + " and " + std::to_string(state_stack));
  }
  const auto u = static_cast<std::size_t>(uavs);
  order_.resize(u);
  std::iota(order_.begin(), order_.end(), 0);
  chosen_.assign(u, -1);
  previous_action_.assign(u, -1);
  observed_.assign(u, 0);
  for (auto* v : {&ee_, &previous_ee_, &local_ee_, &previous_local_ee_, &first_local_ee_,
                  &ee_change_, &reward_}) {
    v->assign(u, 0.0);
  }
  stacks_.assign(u, StateStack(state_stack, state_features()));
  features_.resize(static_cast<std::size_t>(state_features()));
}

void Observer::Start(std::uint64_t episode_seed) {
  order_rng_.seed(DeriveSeed(episode_seed, RngStream::kDecisionOrder, 0));
  for (StateStack& s : stacks_) s.Clear();
  std::fill(previous_action_.begin(), previous_action_.end(), -1);
  std::fill(chosen_.begin(), chosen_.end(), -1);
  std::fill(observed_.begin(), observed_.end(), 0);
}

void Observer::Measure(const Environment& env) {
  if (env.uavs() != uavs_) {
    throw std::invalid_argument("observer: made for " + std::to_string(uavs_) +
                                " UAVs, the environment has " + std::to_string(env.uavs()));
  }
  const bool first = env.t() == 1;
  for (int i = 0; i < uavs_; ++i) {
    ee_[i] = UavEeBitsPerJ(env, i);
    local_ee_[i] = LocalEeBitsPerJ(env, i);
    if (first) {
      first_local_ee_[i] = local_ee_[i];
      ee_change_[i] = 0.0;
      reward_[i] = 0.0;
    } else {
      ee_change_[i] = previous_ee_[i] > 0.0 ? (ee_[i] - previous_ee_[i]) / previous_ee_[i] : 0.0;
      reward_[i] = first_local_ee_[i] > 0.0
                       ? (local_ee_[i] - previous_local_ee_[i]) / first_local_ee_[i]
                       : 0.0;
    }
  }
  if (reward_kind_ == Reward::kDifference) {
    if (!first) difference_.Compute(env, before_, first_local_ee_, reward_);
    before_.Capture(env);
  }
  if (reward_kind_ == Reward::kTeam) {
    double bits = 0.0, joules = 0.0;
    for (int i = 0; i < uavs_; ++i) {
      bits += env.throughput_bits()[i];
      joules += env.energy_j()[i];
    }
    fleet_ee_ = joules > 0.0 ? bits / joules : 0.0;
    if (first) first_fleet_ee_ = fleet_ee_;
    const double team =
        !first && first_fleet_ee_ > 0.0 ? (fleet_ee_ - previous_fleet_ee_) / first_fleet_ee_ : 0.0;
    std::fill(reward_.begin(), reward_.end(), team);
  }
}

void Observer::BeginDecisions() {
  std::iota(order_.begin(), order_.end(), 0);
  if (decision_order_ == DecisionOrder::kRandom) {
    // Fisher-Yates with our own uniform draws (reproducible across standard libraries).
    for (int k = uavs_ - 1; k > 0; --k) {
      std::swap(order_[k], order_[UniformIndex(order_rng_, static_cast<std::uint64_t>(k) + 1)]);
    }
  }
  BeginFinal();
}

void Observer::BeginFinal() {
  std::fill(chosen_.begin(), chosen_.end(), -1);
  std::fill(observed_.begin(), observed_.end(), 0);
}

void Observer::Encode(const Environment& env, int uav) {
  const bool previous = communication_ == Communication::kPrevious;
  EncodeState(env, uav, ee_change_[uav], previous_action_[uav],
              previous ? previous_action_ : chosen_, communication_ != Communication::kNone,
              features_, encoding_);
}

std::span<const float> Observer::Observe(const Environment& env, int uav) {
  Encode(env, uav);
  stacks_[uav].Push(features_);
  observed_[uav] = 1;
  return stacks_[uav].data();
}

void Observer::Peek(const Environment& env, int uav, std::span<float> out) {
  const std::span<const float> stacked = stacks_[uav].data();
  if (observed_[uav]) {
    std::copy(stacked.begin(), stacked.end(), out.begin());
    return;
  }
  Encode(env, uav);
  std::copy(features_.begin(), features_.end(), out.begin());
  const int n = state_features();
  for (int d = 1; d < depth_; ++d) {
    // The entry that Push would shift into slot d; an empty stack repeats the new state.
    const float* from = stacks_[uav].size() == 0 ? features_.data() : stacked.data() + (d - 1) * n;
    std::copy(from, from + n, out.begin() + d * n);
  }
}

void Observer::Choose(int uav, int action) { chosen_[uav] = action; }

void Observer::EndDecisions() {
  for (int i = 0; i < uavs_; ++i) {
    previous_action_[i] = chosen_[i];
    previous_ee_[i] = ee_[i];
    previous_local_ee_[i] = local_ee_[i];
  }
  previous_fleet_ee_ = fleet_ee_;
}

}  // namespace fwuav
