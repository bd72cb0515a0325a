// NStepReturns: n-step transitions by hand, while an episode goes on and where a termination,
// a truncation or a dropped episode cuts the window; one step at a time with n = 1.
#include "rl/agents/n_step_returns.h"

#include <gtest/gtest.h>

#include <vector>

#include "rl/agents/replay_buffer.h"

namespace gymrpc::agents {
namespace {

// Step t of an episode: observation t, action 10 + t, reward t + 1, next observation t + 1.
void Step(NStepReturns& n_step, ReplayBuffer& buffer, int t, bool terminated, bool truncated,
          std::vector<int64_t>* slots) {
  const float observation = static_cast<float>(t);
  const float action = 10.0f + t;
  const float next = t + 1.0f;
  n_step.Add(&observation, &action, t + 1.0f, &next, terminated, truncated, buffer, slots);
}

struct Stored {
  float observation;
  float action;
  float reward;
  float next_observation;
  float terminated;
  float steps;
};

std::vector<Stored> Read(const ReplayBuffer& buffer, const std::vector<int64_t>& slots) {
  ReplayBuffer::Batch batch;
  buffer.Gather(slots, &batch);
  std::vector<Stored> stored;
  for (int j = 0; j < static_cast<int>(slots.size()); ++j) {
    stored.push_back({batch.observations(0, j), batch.actions(0, j), batch.rewards(j),
                      batch.next_observations(0, j), batch.terminated(j), batch.return_steps(j)});
  }
  return stored;
}

void ExpectStored(const Stored& s, float observation, float reward, float next, bool terminated,
                  int steps) {
  EXPECT_EQ(s.observation, observation);
  EXPECT_EQ(s.action, 10.0f + observation);
  EXPECT_FLOAT_EQ(s.reward, reward) << observation;
  EXPECT_EQ(s.next_observation, next) << observation;
  EXPECT_EQ(s.terminated, terminated ? 1.0f : 0.0f) << observation;
  EXPECT_EQ(s.steps, static_cast<float>(steps)) << observation;
}

TEST(NStepReturnsTest, ATerminationInsideTheWindowStopsTheBootstrap) {
  // n = 3, discount 0.5, rewards 1, 2, 3, 4, 5; step 4 terminates.
  NStepReturns n_step(3, 0.5, 1, 1);
  ReplayBuffer buffer(100, 1, 1);
  std::vector<int64_t> slots;
  Step(n_step, buffer, 0, false, false, &slots);
  Step(n_step, buffer, 1, false, false, &slots);
  EXPECT_TRUE(slots.empty());
  EXPECT_EQ(n_step.pending(), 2);
  Step(n_step, buffer, 2, false, false, &slots);
  ASSERT_EQ(slots.size(), 1u);
  Step(n_step, buffer, 3, false, false, &slots);
  Step(n_step, buffer, 4, /*terminated=*/true, false, &slots);
  ASSERT_EQ(slots.size(), 5u);
  EXPECT_EQ(n_step.pending(), 0);
  const std::vector<Stored> s = Read(buffer, slots);
  ExpectStored(s[0], 0, 1 + 0.5f * 2 + 0.25f * 3, 3, false, 3);
  ExpectStored(s[1], 1, 2 + 0.5f * 3 + 0.25f * 4, 4, false, 3);
  ExpectStored(s[2], 2, 3 + 0.5f * 4 + 0.25f * 5, 5, true, 3);
  ExpectStored(s[3], 3, 4 + 0.5f * 5, 5, true, 2);
  ExpectStored(s[4], 4, 5, 5, true, 1);
}

TEST(NStepReturnsTest, ATruncationInsideTheWindowBootstrapsFromTheLastNextState) {
  NStepReturns n_step(3, 0.5, 1, 1);
  ReplayBuffer buffer(100, 1, 1);
  std::vector<int64_t> slots;
  for (int t = 0; t < 4; ++t) Step(n_step, buffer, t, false, /*truncated=*/t == 3, &slots);
  ASSERT_EQ(slots.size(), 4u);
  const std::vector<Stored> s = Read(buffer, slots);
  ExpectStored(s[0], 0, 1 + 0.5f * 2 + 0.25f * 3, 3, false, 3);
  ExpectStored(s[1], 1, 2 + 0.5f * 3 + 0.25f * 4, 4, false, 3);
  ExpectStored(s[2], 2, 3 + 0.5f * 4, 4, false, 2);
  ExpectStored(s[3], 3, 4, 4, false, 1);
}

TEST(NStepReturnsTest, AnEpisodeShorterThanTheWindowAndTheNextOneStartFresh) {
  NStepReturns n_step(3, 0.9, 1, 1);
  ReplayBuffer buffer(100, 1, 1);
  std::vector<int64_t> slots;
  Step(n_step, buffer, 0, false, false, &slots);
  Step(n_step, buffer, 1, true, false, &slots);
  ASSERT_EQ(slots.size(), 2u);
  std::vector<Stored> s = Read(buffer, slots);
  ExpectStored(s[0], 0, 1 + 0.9f * 2, 2, true, 2);
  ExpectStored(s[1], 1, 2, 2, true, 1);
  // The next episode's window holds none of the last one's steps.
  slots.clear();
  for (int t = 5; t < 8; ++t) Step(n_step, buffer, t, false, false, &slots);
  ASSERT_EQ(slots.size(), 1u);
  ExpectStored(Read(buffer, slots)[0], 5, 6 + 0.9f * 7 + 0.81f * 8, 8, false, 3);
}

TEST(NStepReturnsTest, AFlushStoresADroppedEpisodeAsCut) {
  NStepReturns n_step(4, 0.5, 1, 1);
  ReplayBuffer buffer(100, 1, 1);
  std::vector<int64_t> slots;
  Step(n_step, buffer, 0, false, false, &slots);
  Step(n_step, buffer, 1, false, false, &slots);
  n_step.Flush(buffer, &slots);
  ASSERT_EQ(slots.size(), 2u);
  const std::vector<Stored> s = Read(buffer, slots);
  ExpectStored(s[0], 0, 1 + 0.5f * 2, 2, false, 2);
  ExpectStored(s[1], 1, 2, 2, false, 1);
  n_step.Flush(buffer, &slots);
  EXPECT_EQ(slots.size(), 2u);
}

TEST(NStepReturnsTest, OneStepStoresEveryStepAsItCame) {
  NStepReturns n_step(1, 0.99, 1, 1);
  ReplayBuffer buffer(100, 1, 1);
  std::vector<int64_t> slots;
  Step(n_step, buffer, 0, false, false, &slots);
  Step(n_step, buffer, 1, false, true, &slots);
  Step(n_step, buffer, 2, true, false, &slots);
  ASSERT_EQ(slots.size(), 3u);
  const std::vector<Stored> s = Read(buffer, slots);
  ExpectStored(s[0], 0, 1, 1, false, 1);
  ExpectStored(s[1], 1, 2, 2, false, 1);
  ExpectStored(s[2], 2, 3, 3, true, 1);
}

}  // namespace
}  // namespace gymrpc::agents
