// ReplayBuffer: batch layout (one sample per column, every field from the same transition), the
// ring overwriting its oldest entries, uniform sampling frequencies, and gathering given slots.
#include "rl/agents/replay_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "common/rng.h"

namespace gymrpc::agents {
namespace {

// Transition i: observation (i, 10 i), action (-i), reward 100 i, next observation
// (i + 0.5, 10 i + 0.5), terminated when i is odd.
void AddTransition(ReplayBuffer& buffer, int i) {
  const float obs[2] = {static_cast<float>(i), 10.0f * i};
  const float action[1] = {-static_cast<float>(i)};
  const float next[2] = {i + 0.5f, 10.0f * i + 0.5f};
  buffer.Add(obs, action, 100.0f * i, next, i % 2 == 1);
}

TEST(ReplayBufferTest, BatchLayoutKeepsTransitionsTogether) {
  ReplayBuffer buffer(10, 2, 1);
  for (int i = 0; i < 5; ++i) AddTransition(buffer, i);
  EXPECT_EQ(buffer.size(), 5);
  ReplayBuffer::Batch batch;
  Rng rng(1);
  buffer.Sample(32, rng, &batch);
  ASSERT_EQ(batch.observations.rows(), 2);
  ASSERT_EQ(batch.observations.cols(), 32);
  ASSERT_EQ(batch.actions.rows(), 1);
  ASSERT_EQ(batch.rewards.size(), 32);
  ASSERT_EQ(batch.next_observations.cols(), 32);
  ASSERT_EQ(batch.terminated.size(), 32);
  for (int j = 0; j < 32; ++j) {
    const float i = batch.observations(0, j);
    EXPECT_EQ(i, std::round(i));
    EXPECT_GE(i, 0.0f);
    EXPECT_LT(i, 5.0f);
    EXPECT_EQ(batch.observations(1, j), 10.0f * i);
    EXPECT_EQ(batch.actions(0, j), -i);
    EXPECT_EQ(batch.rewards(j), 100.0f * i);
    EXPECT_EQ(batch.next_observations(0, j), i + 0.5f);
    EXPECT_EQ(batch.next_observations(1, j), 10.0f * i + 0.5f);
    EXPECT_EQ(batch.terminated(j), static_cast<int>(i) % 2 == 1 ? 1.0f : 0.0f);
  }
  // A second sample of the same size reuses the matrices.
  const float* data = batch.observations.data();
  buffer.Sample(32, rng, &batch);
  EXPECT_EQ(batch.observations.data(), data);
}

TEST(ReplayBufferTest, RingOverwritesOldest) {
  ReplayBuffer buffer(4, 2, 1);
  for (int i = 0; i < 10; ++i) AddTransition(buffer, i);
  EXPECT_EQ(buffer.size(), 4);
  EXPECT_EQ(buffer.capacity(), 4);
  ReplayBuffer::Batch batch;
  Rng rng(2);
  buffer.Sample(400, rng, &batch);
  std::vector<int> seen(10, 0);
  for (int j = 0; j < 400; ++j) ++seen[static_cast<int>(batch.observations(0, j))];
  for (int i = 0; i < 6; ++i) EXPECT_EQ(seen[i], 0) << i;
  for (int i = 6; i < 10; ++i) EXPECT_GT(seen[i], 0) << i;
}

TEST(ReplayBufferTest, SamplesUniformly) {
  const int n = 8;
  ReplayBuffer buffer(n, 2, 1);
  for (int i = 0; i < n; ++i) AddTransition(buffer, i);
  ReplayBuffer::Batch batch;
  Rng rng(3);
  std::vector<double> counts(n, 0.0);
  const int rounds = 1000, size = 100;
  for (int r = 0; r < rounds; ++r) {
    buffer.Sample(size, rng, &batch);
    for (int j = 0; j < size; ++j) ++counts[static_cast<int>(batch.observations(0, j))];
  }
  // Chi-squared with 7 degrees of freedom: P(chi2 > 24.3) = 0.001.
  const double expected = static_cast<double>(rounds * size) / n;
  double chi2 = 0.0;
  for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 24.3);
  // And not degenerate: every index drawn.
  for (double c : counts) EXPECT_GT(c, 0.0);
}

TEST(ReplayBufferTest, GathersSlotsWithTheirReturnSteps) {
  ReplayBuffer buffer(4, 2, 1);
  std::vector<int64_t> slots;
  for (int i = 0; i < 6; ++i) {
    const float obs[2] = {static_cast<float>(i), 10.0f * i};
    const float action[1] = {-static_cast<float>(i)};
    slots.push_back(buffer.Add(obs, action, 100.0f * i, obs, false, 1 + i % 3));
  }
  EXPECT_EQ(slots, (std::vector<int64_t>{0, 1, 2, 3, 0, 1}));
  ReplayBuffer::Batch batch;
  const std::vector<int64_t> wanted = {3, 0, 0, 2};
  buffer.Gather(wanted, &batch);
  ASSERT_EQ(batch.observations.cols(), 4);
  const std::vector<float> transition = {3, 4, 4, 2};  // slot 0 was overwritten by 4
  for (int j = 0; j < 4; ++j) {
    const float i = transition[j];
    EXPECT_EQ(batch.observations(0, j), i);
    EXPECT_EQ(batch.actions(0, j), -i);
    EXPECT_EQ(batch.rewards(j), 100.0f * i);
    EXPECT_EQ(batch.return_steps(j), 1.0f + static_cast<int>(i) % 3);
  }
  // Uniform samples carry them too (1 by default).
  ReplayBuffer one(2, 2, 1);
  AddTransition(one, 0);
  Rng rng(4);
  one.Sample(3, rng, &batch);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(batch.return_steps(j), 1.0f);
}

}  // namespace
}  // namespace gymrpc::agents
