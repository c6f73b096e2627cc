#include "agents/n_step_queue.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fwuav {

NStepQueue::NStepQueue(int n, double discount, int state_size)
    : n_(n), discount_(discount), state_size_(state_size) {
  if (n < 1 || state_size < 1) {
    throw std::invalid_argument("NStepQueue: needs n >= 1 and state_size >= 1, got " +
                                std::to_string(n) + " and " + std::to_string(state_size));
  }
  states_.assign(static_cast<std::size_t>(n) * state_size, 0.0f);
  actions_.assign(n, 0);
  rewards_.assign(n, 0);
  returns_.assign(n, 0.0);
}

void NStepQueue::Push(std::span<const float> state, int action) {
  if (count_ == n_) throw std::logic_error("NStepQueue::Push: n decisions already pending");
  if (static_cast<int>(state.size()) != state_size_) {
    throw std::invalid_argument("NStepQueue::Push: state of " + std::to_string(state.size()) +
                                " floats, expected " + std::to_string(state_size_));
  }
  const int slot = Slot(count_);
  std::copy(state.begin(), state.end(),
            states_.begin() + static_cast<std::ptrdiff_t>(slot) * state_size_);
  actions_[slot] = action;
  rewards_[slot] = 0;
  returns_[slot] = 0.0;
  ++count_;
}

bool NStepQueue::Complete(double reward) {
  for (int k = 0; k < count_; ++k) {
    const int slot = Slot(k);
    // The first reward is assigned, not added to 0, so that n = 1 stores R itself (even -0.0).
    if (rewards_[slot] == 0) {
      returns_[slot] = reward;
    } else {
      double weight = discount_;  // gamma^m for the m-th reward after the first
      for (int m = 1; m < rewards_[slot]; ++m) weight *= discount_;
      returns_[slot] += weight * reward;
    }
    ++rewards_[slot];
  }
  return count_ > 0 && rewards_[head_] == n_;
}

void NStepQueue::Pop() {
  if (count_ == 0) throw std::logic_error("NStepQueue::Pop: nothing pending");
  head_ = Slot(1);
  --count_;
}

void NStepQueue::Clear() {
  head_ = 0;
  count_ = 0;
}

std::span<const float> NStepQueue::oldest_state() const {
  return std::span<const float>(states_).subspan(static_cast<std::size_t>(head_) * state_size_,
                                                 state_size_);
}

}  // namespace fwuav
