// Many clients at once, with one io thread and with several: each client's environments give
// exactly the trajectories that the same environment gives in-process, whatever the others do
// at the same time, over unary calls and Session streams alike.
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

constexpr int kClients = 8;
constexpr int kSteps = 300;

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

// The environment each client plays: discrete and physics, one after the other.
std::string EnvOf(int client) { return client % 2 == 0 ? "Taxi-v3" : "CartPole-v1"; }

class ConcurrentClientsTest : public ::testing::TestWithParam<int> {};

TEST_P(ConcurrentClientsTest, EveryClientGetsItsOwnTrajectories) {
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server =
      testing::ServerProcess::Start({absl::StrCat("--io_threads=", GetParam())});
  ASSERT_TRUE(server.ok()) << server.status();
  std::vector<Trajectory> remote(kClients);
  std::vector<std::thread> clients;
  for (int client = 0; client < kClients; ++client) {
    clients.emplace_back([&, client] {
      // A channel each, as separate trainer processes would have; half of them stream.
      auto channel = grpc::CreateChannel((*server)->target(), grpc::InsecureChannelCredentials());
      absl::StatusOr<std::unique_ptr<RemoteEnv>> env =
          RemoteEnv::Make(channel, EnvOf(client), {}, {.streaming = client % 4 < 2});
      if (!env.ok()) {
        remote[client].error = env.status().ToString();
        return;
      }
      remote[client] = Play(**env, /*seed=*/client);
    });
  }
  for (std::thread& client : clients) client.join();

  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterToyTextEnvs(registry).ok());
  ASSERT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  for (int client = 0; client < kClients; ++client) {
    SCOPED_TRACE(absl::StrCat("client ", client, " on ", EnvOf(client)));
    ASSERT_EQ(remote[client].error, "");
    std::unique_ptr<envs::Env> local = *registry.Make(EnvOf(client));
    const Trajectory expected = Play(*local, /*seed=*/client);
    ASSERT_EQ(expected.error, "");
    EXPECT_EQ(remote[client].observations, expected.observations);
    EXPECT_EQ(remote[client].rewards, expected.rewards);
  }
  EXPECT_EQ((*server)->Stop(), 0);
}

INSTANTIATE_TEST_SUITE_P(IoThreads, ConcurrentClientsTest, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return absl::StrCat(param.param, "IoThreads");
                         });

}  // namespace
}  // namespace gymrpc::client
