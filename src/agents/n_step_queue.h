#ifndef FWUAV_AGENTS_N_STEP_QUEUE_H_
#define FWUAV_AGENTS_N_STEP_QUEUE_H_

#include <span>
#include <vector>

namespace fwuav {

// One agent's decisions waiting for their n-step return (ddqn.n_step): the transition of the
// decision d is (s_d, a_d, G_d, s_{d+n}) with G_d = sum_{m<n} gamma^m R_{d+m}, where R_e is the
// reward of decision e (with ddqn.action_repeat, the sum of the rewards of the timesteps it
// spans) and gamma^m counts decisions. Decisions that the episode's end leaves with fewer than n
// rewards are dropped (Clear), never stored with a shorter sum: the learner bootstraps every
// stored transition with gamma^n. With n = 1 the stored return is R_d itself, bit for bit.
// Allocation free after construction.
class NStepQueue {
 public:
  NStepQueue(int n, double discount, int state_size);

  // The decision (s, a) taken now (at most n are pending: call Complete before the next Push).
  void Push(std::span<const float> state, int action);
  // The reward of the latest pushed decision became known: adds gamma^m R to the decision m
  // decisions older, for every pending decision. Returns true if the oldest pending decision now
  // has its n rewards: read it with oldest_*(), then Pop().
  bool Complete(double reward);
  void Pop();
  // Drops every pending decision (the end of an episode).
  void Clear();

  int pending() const { return count_; }
  std::span<const float> oldest_state() const;
  int oldest_action() const { return actions_[head_]; }
  double oldest_return() const { return returns_[head_]; }

 private:
  int Slot(int k) const { return (head_ + k) % n_; }

  int n_;
  double discount_;
  int state_size_;
  int head_ = 0;   // slot of the oldest pending decision
  int count_ = 0;  // pending decisions
  std::vector<float> states_;
  std::vector<int> actions_;
  std::vector<int> rewards_;  // rewards received per slot
  std::vector<double> returns_;
};

}  // namespace fwuav

#endif  // FWUAV_AGENTS_N_STEP_QUEUE_H_
