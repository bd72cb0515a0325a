// The load test: 32 clients at once, each with a channel of its own and three environments,
// with one io thread and with two. Every environment gives exactly the trajectory that the same
// environment gives in-process, whatever the others do at the same time, over unary calls and
// Session streams alike: no step lost, none repeated, none crossed with another client's.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client_cpp/remote_env.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "tests/integration/server_process.h"

namespace gymrpc::client {
namespace {

constexpr int kClients = 32;
constexpr int kSteps = 300;
// Each client's environments: discrete and physics.
constexpr const char* kEnvIds[] = {"Taxi-v3", "CartPole-v1", "GridWorld-v0"};
constexpr int kEnvsPerClient = 3;

// What one client saw, step by step: observations and rewards, flattened.
struct Trajectory {
  std::vector<Tensor> observations;
  std::vector<double> rewards;
  std::string error;  // the first failed call, if any
};

// Plays `kSteps` steps of seeded random actions on `env` (reset with `seed`, and with no seed
// after an episode ends); a client::Env or an envs::Env, which have the same calls.
template <typename AnyEnv>
Trajectory Play(AnyEnv& env, uint64_t seed) {
  Trajectory trajectory;
  absl::StatusOr<ResetResult> reset = env.Reset(seed, {});
  if (!reset.ok()) {
    trajectory.error = reset.status().ToString();
    return trajectory;
  }
  trajectory.observations.push_back(reset->observation);
  Rng actions(seed);
  for (int t = 0; t < kSteps; ++t) {
    absl::StatusOr<StepResult> step = env.Step(env.action_space().Sample(actions));
    if (!step.ok()) {
      trajectory.error = absl::StrCat("step ", t, ": ", step.status().ToString());
      return trajectory;
    }
    trajectory.observations.push_back(step->observation);
    trajectory.rewards.push_back(step->reward);
    if (step->terminated || step->truncated) {
      reset = env.Reset(std::nullopt, {});
      if (!reset.ok()) {
        trajectory.error = reset.status().ToString();
        return trajectory;
      }
      trajectory.observations.push_back(reset->observation);
    }
  }
  return trajectory;
}

// The seed of client c's environment e, different for every environment of the test.
uint64_t SeedOf(int client, int env) {
  return static_cast<uint64_t>(client * kEnvsPerClient + env);
}

class ConcurrentClientsTest : public ::testing::TestWithParam<int> {};

TEST_P(ConcurrentClientsTest, EveryClientGetsItsOwnTrajectories) {
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server =
      testing::ServerProcess::Start({absl::StrCat("--io_threads=", GetParam())});
  ASSERT_TRUE(server.ok()) << server.status();
  std::vector<std::vector<Trajectory>> remote(kClients, std::vector<Trajectory>(kEnvsPerClient));
  std::vector<std::thread> clients;
  for (int client = 0; client < kClients; ++client) {
    clients.emplace_back([&, client] {
      // A channel each, as separate trainer processes would have, and all three environments
      // alive at once; every other one streams.
      auto channel = grpc::CreateChannel((*server)->target(), grpc::InsecureChannelCredentials());
      std::vector<std::unique_ptr<RemoteEnv>> envs;
      for (int e = 0; e < kEnvsPerClient; ++e) {
        absl::StatusOr<std::unique_ptr<RemoteEnv>> env =
            RemoteEnv::Make(channel, kEnvIds[e], {}, {.streaming = (client + e) % 2 == 0});
        if (!env.ok()) {
          remote[client][e].error = env.status().ToString();
          return;
        }
        envs.push_back(*std::move(env));
      }
      for (int e = 0; e < kEnvsPerClient; ++e) {
        remote[client][e] = Play(*envs[e], SeedOf(client, e));
      }
    });
  }
  for (std::thread& client : clients) client.join();

  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterToyTextEnvs(registry).ok());
  ASSERT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  for (int client = 0; client < kClients; ++client) {
    for (int e = 0; e < kEnvsPerClient; ++e) {
      SCOPED_TRACE(absl::StrCat("client ", client, " on ", kEnvIds[e]));
      ASSERT_EQ(remote[client][e].error, "");
      std::unique_ptr<envs::Env> local = *registry.Make(kEnvIds[e]);
      const Trajectory expected = Play(*local, SeedOf(client, e));
      ASSERT_EQ(expected.error, "");
      EXPECT_EQ(remote[client][e].observations, expected.observations);
      EXPECT_EQ(remote[client][e].rewards, expected.rewards);
    }
  }
  EXPECT_EQ((*server)->Stop(), 0);
}

INSTANTIATE_TEST_SUITE_P(IoThreads, ConcurrentClientsTest, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return absl::StrCat(param.param, "IoThreads");
                         });

}  // namespace
}  // namespace gymrpc::client
