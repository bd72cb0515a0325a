// The vector training loop against in-process vector environments: each copy's steps reach
// the agent as the single-environment loop would show them (final observations at the ends of
// episodes included), budgets are exact, and what it cannot train is refused.
#include "rl/train/vector_loop.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "rl/agents/make_agent.h"
#include "rl/train/loop.h"
#include "tests/unit/test_envs.h"

namespace gymrpc::train {
namespace {

// Always pushes left and records what it is shown.
class RecordingAgent final : public agents::Agent {
 public:
  Tensor Act(const Tensor&, bool) override { return Tensor::Scalar(int64_t{0}); }
  void Observe(const agents::Experience& experience) override { experiences.push_back(experience); }
  void EndEpisode() override { ++episodes; }
  absl::Status Save(const std::string&) const override { return absl::OkStatus(); }
  absl::Status Load(const std::string&) override { return absl::OkStatus(); }

  std::vector<agents::Experience> experiences;
  int episodes = 0;
};

std::unique_ptr<testing::InProcessVectorEnv> MakeVector(int n, AutoresetMode mode) {
  envs::Registry registry;
  EXPECT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  absl::StatusOr<std::unique_ptr<envs::VectorEnv>> env =
      envs::MakeVectorEnv(registry, "CartPole-v1", n, {}, /*max_episode_steps=*/8, mode);
  EXPECT_TRUE(env.ok()) << env.status();
  return std::make_unique<testing::InProcessVectorEnv>(*std::move(env));
}

std::unique_ptr<testing::InProcessEnv> MakeSingle() {
  envs::Registry registry;
  EXPECT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  return std::make_unique<testing::InProcessEnv>(
      *registry.Make("CartPole-v1", {}, "", /*max_episode_steps=*/8));
}

TEST(VectorLoopTest, EachCopySeesWhatOneEnvironmentSeededSeedPlusIShows) {
  constexpr int kCopies = 3;
  constexpr int64_t kSteps = 3 * 40;
  auto envs = MakeVector(kCopies, AutoresetMode::kSameStep);
  auto eval_env = MakeSingle();
  RecordingAgent agent;
  absl::StatusOr<TrainingResult> result =
      TrainVector(*envs, *eval_env, agent, {.max_steps = kSteps, .seed = 5, .eval_episodes = 1});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->steps, kSteps);
  ASSERT_EQ(agent.experiences.size(), static_cast<size_t>(kSteps));
  for (int i = 0; i < kCopies; ++i) {
    // The same agent on one environment reset with seed 5 + i, for the copy's 40 steps.
    auto single = MakeSingle();
    RecordingAgent reference;
    ASSERT_TRUE(Train(*single, *eval_env, reference,
                      {.max_steps = kSteps / kCopies,
                       .seed = 5 + static_cast<uint64_t>(i),
                       .eval_episodes = 1})
                    .ok());
    int ends = 0;
    for (int t = 0; t < kSteps / kCopies; ++t) {
      const agents::Experience& got = agent.experiences[t * kCopies + i];
      const agents::Experience& want = reference.experiences[t];
      ASSERT_EQ(got.observation, want.observation) << "copy " << i << " step " << t;
      ASSERT_EQ(got.next_observation, want.next_observation) << "copy " << i << " step " << t;
      EXPECT_EQ(got.reward, want.reward);
      EXPECT_EQ(got.terminated, want.terminated);
      EXPECT_EQ(got.truncated, want.truncated);
      ends += want.terminated || want.truncated;
    }
    EXPECT_GE(ends, 2) << "the episode ends were exercised";
  }
  EXPECT_EQ(agent.episodes, result->episodes);
  EXPECT_GT(result->episodes, kCopies);
}

TEST(VectorLoopTest, AnEpisodeBudgetCountsEpisodesOfEveryCopy) {
  auto envs = MakeVector(4, AutoresetMode::kSameStep);
  auto eval_env = MakeSingle();
  RecordingAgent agent;
  absl::StatusOr<TrainingResult> result =
      TrainVector(*envs, *eval_env, agent, {.max_episodes = 10, .eval_episodes = 1});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->episodes, 10);
  EXPECT_EQ(result->episode_returns.size(), 10u);
}

TEST(VectorLoopTest, OtherAutoresetModesAndOnPolicyAgentsAreRefused) {
  auto eval_env = MakeSingle();
  RecordingAgent agent;
  auto next_step = MakeVector(2, AutoresetMode::kNextStep);
  EXPECT_EQ(TrainVector(*next_step, *eval_env, agent, {.max_steps = 10}).status().code(),
            absl::StatusCode::kInvalidArgument);
  auto same_step = MakeVector(2, AutoresetMode::kSameStep);
  // CartPole-v1's velocities are unbounded, as in Gymnasium 1.x: the table needs finite ranges.
  agents::Hyperparameters ranges(std::map<std::string, std::string>{
      {"observation_low", "-4.8,-5,-0.42,-5"}, {"observation_high", "4.8,5,0.42,5"}});
  absl::StatusOr<std::unique_ptr<agents::Agent>> sarsa = agents::MakeAgent(
      "sarsa", same_step->single_observation_space(), same_step->single_action_space(), ranges, 0);
  ASSERT_TRUE(sarsa.ok()) << sarsa.status();
  absl::Status refused = TrainVector(*same_step, *eval_env, **sarsa, {.max_steps = 10}).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(refused.message().find("consecutive steps of one episode"), absl::string_view::npos);
  EXPECT_NE(refused.message().find("without --num_envs"), absl::string_view::npos);
}

}  // namespace
}  // namespace gymrpc::train
