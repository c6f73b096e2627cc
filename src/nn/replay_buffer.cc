#include "nn/replay_buffer.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fwuav {

ReplayBuffer::ReplayBuffer(int capacity, int state_size)
    : capacity_(capacity), state_size_(state_size) {
  if (capacity <= 0) {
    throw std::invalid_argument("ReplayBuffer capacity must be > 0, got " +
                                std::to_string(capacity));
  }
  if (state_size <= 0) {
    throw std::invalid_argument("ReplayBuffer state_size must be > 0, got " +
                                std::to_string(state_size));
  }
  const std::size_t n = static_cast<std::size_t>(capacity) * state_size;
  states_.assign(n, 0.0f);
  next_states_.assign(n, 0.0f);
  actions_.assign(capacity, 0);
  rewards_.assign(capacity, 0.0f);
}

void ReplayBuffer::Add(std::span<const float> state, int action, float reward,
                       std::span<const float> next_state) {
  if (state.size() != static_cast<std::size_t>(state_size_) ||
      next_state.size() != static_cast<std::size_t>(state_size_)) {
    throw std::invalid_argument(
        "ReplayBuffer::Add: states must have " + std::to_string(state_size_) + " values, got " +
        std::to_string(state.size()) + " and " + std::to_string(next_state.size()));
  }
  if (action < 0) {
    throw std::invalid_argument("ReplayBuffer::Add: negative action " + std::to_string(action));
  }
  const std::size_t offset = static_cast<std::size_t>(write_position_) * state_size_;
  std::copy(state.begin(), state.end(), states_.begin() + offset);
  std::copy(next_state.begin(), next_state.end(), next_states_.begin() + offset);
  actions_[write_position_] = action;
  rewards_[write_position_] = reward;
  write_position_ = (write_position_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

void ReplayBuffer::SampleIndices(Rng& rng, std::span<int> indices) const {
  if (size_ <= 0) throw std::logic_error("ReplayBuffer::SampleIndices on an empty buffer");
  for (int& index : indices) {
    index = static_cast<int>(UniformIndex(rng, static_cast<std::uint64_t>(size_)));
  }
}

void ReplayBuffer::Gather(std::span<const int> indices, float* states, float* next_states,
                          int* actions, float* rewards) const {
  const std::size_t s = static_cast<std::size_t>(state_size_);
  for (std::size_t j = 0; j < indices.size(); ++j) {
    if (indices[j] < 0 || indices[j] >= size_) {
      throw std::out_of_range("ReplayBuffer::Gather: index " + std::to_string(indices[j]) +
                              " outside [0, " + std::to_string(size_) + ")");
    }
    const std::size_t slot = static_cast<std::size_t>(indices[j]);
    std::copy_n(states_.data() + slot * s, s, states + j * s);
    std::copy_n(next_states_.data() + slot * s, s, next_states + j * s);
    actions[j] = actions_[slot];
    rewards[j] = rewards_[slot];
  }
}

void ReplayBuffer::RestorePosition(int size, int write_position) {
  const bool ok = size >= 0 && size <= capacity_ && write_position >= 0 &&
                  write_position < capacity_ && (size == capacity_ || write_position == size);
  if (!ok) {
    throw std::invalid_argument("ReplayBuffer::RestorePosition: size " + std::to_string(size) +
                                " and write position " + std::to_string(write_position) +
                                " are inconsistent with capacity " + std::to_string(capacity_));
  }
  size_ = size;
  write_position_ = write_position;
}

}  // namespace fwuav
