#include "nn/replay_buffer.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace fwuav {
namespace {

std::vector<float> StateOf(float v, int n = 2) { return std::vector<float>(n, v); }

TEST(ReplayBuffer, FifoOverwritesTheOldest) {
  ReplayBuffer buffer(3, 2);
  EXPECT_EQ(buffer.size(), 0);
  EXPECT_EQ(buffer.capacity(), 3);
  // Transition t: s = (t, t), a = t % 5, r = 10 t, s' = (−t, −t).
  for (int t = 0; t < 5; ++t) {
    buffer.Add(StateOf(t), t % 5, 10.0f * t, StateOf(-t));
    EXPECT_EQ(buffer.size(), std::min(t + 1, 3));
    EXPECT_EQ(buffer.write_position(), (t + 1) % 3);
  }
  // Slots after writes 0,1,2 then 3 → slot 0 and 4 → slot 1: transitions (3, 4, 2).
  const float want_reward[3] = {30, 40, 20};
  const int want_action[3] = {3, 4, 2};
  for (int slot = 0; slot < 3; ++slot) {
    EXPECT_EQ(buffer.rewards()[slot], want_reward[slot]);
    EXPECT_EQ(buffer.actions()[slot], want_action[slot]);
    EXPECT_EQ(buffer.states()[2 * slot], want_reward[slot] / 10);
    EXPECT_EQ(buffer.next_states()[2 * slot + 1], -want_reward[slot] / 10);
  }
  // Gather copies columns.
  const std::vector<int> indices = {2, 0, 0};
  std::vector<float> s(6), s2(6), r(3);
  std::vector<int> a(3);
  buffer.Gather(indices, s.data(), s2.data(), a.data(), r.data());
  EXPECT_EQ(s, (std::vector<float>{2, 2, 3, 3, 3, 3}));
  EXPECT_EQ(s2, (std::vector<float>{-2, -2, -3, -3, -3, -3}));
  EXPECT_EQ(a, (std::vector<int>{2, 3, 3}));
  EXPECT_EQ(r, (std::vector<float>{20, 30, 30}));
}

TEST(ReplayBuffer, SamplesWithinTheFilledPartUniformly) {
  ReplayBuffer buffer(100, 1);
  for (int t = 0; t < 7; ++t) buffer.Add(StateOf(t, 1), 0, 0, StateOf(t, 1));
  std::mt19937_64 rng(42);
  std::vector<int> indices(70000);
  buffer.SampleIndices(rng, indices);
  std::vector<int> counts(7, 0);
  for (int i : indices) {
    ASSERT_GE(i, 0);
    ASSERT_LT(i, 7);  // never an unfilled slot
    ++counts[i];
  }
  // 10 000 expected per slot, binomial sd ≈ 93: ±500 is > 5 sd.
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
  // Same seed, same indices.
  std::mt19937_64 rng2(42);
  std::vector<int> again(70000);
  buffer.SampleIndices(rng2, again);
  EXPECT_EQ(indices, again);
}

TEST(ReplayBuffer, RejectsBadInput) {
  EXPECT_THROW(ReplayBuffer(0, 2), std::invalid_argument);
  EXPECT_THROW(ReplayBuffer(2, 0), std::invalid_argument);
  ReplayBuffer buffer(3, 2);
  std::mt19937_64 rng(1);
  std::vector<int> indices(2);
  EXPECT_THROW(buffer.SampleIndices(rng, indices), std::logic_error);
  EXPECT_THROW(buffer.Add(StateOf(0, 3), 0, 0, StateOf(0)), std::invalid_argument);
  EXPECT_THROW(buffer.Add(StateOf(0), -1, 0, StateOf(0)), std::invalid_argument);
  buffer.Add(StateOf(0), 0, 0, StateOf(0));
  std::vector<float> s(2), s2(2), r(1);
  std::vector<int> a(1);
  EXPECT_THROW(buffer.Gather(std::vector<int>{1}, s.data(), s2.data(), a.data(), r.data()),
               std::out_of_range);
  EXPECT_THROW(buffer.RestorePosition(2, 0),
               std::invalid_argument);  // size < cap needs pos == size
  EXPECT_THROW(buffer.RestorePosition(4, 0), std::invalid_argument);
  buffer.RestorePosition(3, 1);
  EXPECT_EQ(buffer.size(), 3);
  EXPECT_EQ(buffer.write_position(), 1);
}

}  // namespace
}  // namespace fwuav
