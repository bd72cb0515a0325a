// The tuned settings: every pair names a real agent and environment and is accepted whole by
// that agent; an unknown pair says which pairs exist.
#include "rl/agents/tuned_hyperparameters.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "rl/agents/make_agent.h"

namespace gymrpc::agents {
namespace {

TEST(TunedHyperparametersTest, EveryAgentAcceptsItsSettingsWhole) {
  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterToyTextEnvs(registry).ok());
  ASSERT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"q_learning", "Taxi-v3"},   {"sarsa", "Taxi-v3"},           {"dqn", "CartPole-v1"},
      {"ddpg", "Pendulum-v1"},     {"td3", "Pendulum-v1"},         {"sac", "Pendulum-v1"},
      {"ddpg", "PendulumCart-v0"}, {"dqn", "ElevatorDiscrete-v0"}, {"ddpg", "Elevator-v0"},
      {"td3", "Elevator-v0"}};
  for (const auto& [agent, env_id] : pairs) {
    SCOPED_TRACE(agent + " on " + env_id);
    absl::StatusOr<std::map<std::string, std::string>> tuned = TunedHyperparameters(agent, env_id);
    ASSERT_TRUE(tuned.ok()) << tuned.status();
    EXPECT_FALSE(tuned->empty());
    absl::StatusOr<std::unique_ptr<envs::Env>> env = registry.Make(env_id);
    ASSERT_TRUE(env.ok()) << env.status();
    // MakeAgent fails on any name the agent does not read.
    Hyperparameters hyperparameters(*tuned);
    absl::StatusOr<std::unique_ptr<Agent>> made =
        MakeAgent(agent, (*env)->observation_space(), (*env)->action_space(), hyperparameters, 0);
    EXPECT_TRUE(made.ok()) << made.status();
  }
}

TEST(TunedHyperparametersTest, AnUnknownPairListsTheKnownOnes) {
  absl::StatusOr<std::map<std::string, std::string>> tuned = TunedHyperparameters("dqn", "Taxi-v3");
  ASSERT_FALSE(tuned.ok());
  EXPECT_EQ(tuned.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(tuned.status().message()), ::testing::HasSubstr("dqn on CartPole-v1"));
}

}  // namespace
}  // namespace gymrpc::agents
