// A server restarted under a connected client: calls to the server that went away fail with
// UNAVAILABLE at once (never waiting for their deadline), Reconnect makes the environment again
// on the restarted server with the settings it was made with, and gives up with
// DEADLINE_EXCEEDED when the server does not come back. The server is killed (SIGKILL, a crash)
// and a new one started on the same port.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "tests/integration/server_process.h"
#include "tests/integration/start_server.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

// Long enough that a call which waited for it would be seen failing DEADLINE_EXCEEDED.
constexpr std::chrono::milliseconds kLongTimeout{60'000};
// GridWorld-v0's actions.
constexpr int64_t kDown = 1;
constexpr int64_t kRight = 2;

std::shared_ptr<grpc::Channel> ChannelTo(const testing::ServerProcess& server) {
  return grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
}

// Starts `reconnect` on a thread of its own, lets it find the server away for a while, then
// restarts the server on `port` from the test's thread (servers die with the thread that
// started them) and returns the reconnect's status and the new server.
std::pair<absl::Status, std::unique_ptr<testing::ServerProcess>> ReconnectAcrossRestart(
    const std::function<absl::Status()>& reconnect, int port) {
  std::future<absl::Status> reconnected = std::async(std::launch::async, reconnect);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::unique_ptr<testing::ServerProcess> restarted = testing::StartServerOrFail({}, port);
  return {reconnected.get(), std::move(restarted)};
}

class RemoteEnvReconnectTest : public ::testing::TestWithParam<bool> {};

TEST_P(RemoteEnvReconnectTest, CallsToAServerThatWentAwayAreUnavailableAtOnce) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  std::unique_ptr<RemoteEnv> env = *RemoteEnv::Make(
      ChannelTo(*server), "Taxi-v3", {}, {.timeout = kLongTimeout, .streaming = GetParam()});
  ASSERT_TRUE(env->Reset(0).ok());
  ASSERT_TRUE(env->Step(int64_t{1}).ok());
  server->Kill();
  // DEADLINE_EXCEEDED would mean the call waited its 60 s for a server that was not there.
  EXPECT_EQ(env->Step(int64_t{1}).status().code(), absl::StatusCode::kUnavailable);
  EXPECT_EQ(env->Reset(0).status().code(), absl::StatusCode::kUnavailable);
}

TEST_P(RemoteEnvReconnectTest, ReconnectMakesTheEnvironmentAgainWithItsSettings) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  // Settings that all show: the 4x4 grid (16 cells), a living penalty that is not its default
  // (-1), ansi frames and a time limit of 3 steps.
  const Struct kwargs = {{"preset", Value("4x4")}, {"step_reward", Value(-0.5)}};
  std::unique_ptr<RemoteEnv> env = *RemoteEnv::Make(ChannelTo(*server), "GridWorld-v0", kwargs,
                                                    {.render_mode = "ansi",
                                                     .max_episode_steps = 3,
                                                     .timeout = kLongTimeout,
                                                     .streaming = GetParam()});
  ASSERT_TRUE(env->Reset(0).ok());
  ASSERT_TRUE(env->Step(kRight).ok());
  const std::string old_handle = env->handle();
  server->Kill();
  ASSERT_EQ(env->Step(kRight).status().code(), absl::StatusCode::kUnavailable);

  auto [reconnected, restarted] =
      ReconnectAcrossRestart([&env] { return env->Reconnect(); }, server->port());
  ASSERT_NE(restarted, nullptr);
  ASSERT_TRUE(reconnected.ok()) << reconnected;
  EXPECT_NE(env->handle(), old_handle);
  EXPECT_EQ(env->observation_space(), Space::Discrete(16));
  EXPECT_EQ(env->spec().max_episode_steps(), 3);
  // The episode in flight was lost: the new environment needs its reset.
  EXPECT_EQ(env->Step(kRight).status().code(), absl::StatusCode::kFailedPrecondition);
  absl::StatusOr<ResetResult> reset = env->Reset(0);
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(reset->observation.AsInt64(0), 0);
  const int64_t actions[] = {kRight, kRight, kDown};
  for (int t = 0; t < 3; ++t) {
    absl::StatusOr<StepResult> step = env->Step(actions[t]);
    ASSERT_TRUE(step.ok()) << step.status();
    EXPECT_EQ(step->reward, -0.5);
    EXPECT_EQ(step->truncated, t == 2) << "step " << t;
  }
  EXPECT_EQ(env->Step(kRight).status().code(), absl::StatusCode::kFailedPrecondition);
  absl::StatusOr<RenderFrame> frame = env->Render();
  ASSERT_TRUE(frame.ok()) << frame.status();
  EXPECT_FALSE(std::get<std::string>(*frame).empty());
  EXPECT_EQ(restarted->Stop(), 0);
}

INSTANTIATE_TEST_SUITE_P(UnaryAndStreaming, RemoteEnvReconnectTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& param) {
                           return param.param ? "Streaming" : "Unary";
                         });

TEST(RemoteEnvReconnectTest, ReconnectGivesUpWithDeadlineExceededWhileTheServerStaysAway) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  std::unique_ptr<RemoteEnv> env =
      *RemoteEnv::Make(ChannelTo(*server), "Taxi-v3", {},
                       {.timeout = kLongTimeout,
                        .reconnect = {.initial_backoff = std::chrono::milliseconds(50),
                                      .max_backoff = std::chrono::milliseconds(200),
                                      .deadline = std::chrono::milliseconds(1'000)}});
  ASSERT_TRUE(env->Reset(0).ok());
  server->Kill();
  const absl::Status gave_up = env->Reconnect();
  EXPECT_EQ(gave_up.code(), absl::StatusCode::kDeadlineExceeded) << gave_up;
  EXPECT_THAT(std::string(gave_up.message()), HasSubstr("did not answer within 1 s"));
  EXPECT_THAT(std::string(gave_up.message()), HasSubstr("UNAVAILABLE"));

  // Giving up left the environment as it was: once the server is back, Reconnect works (within
  // a few tries of its short deadline, on a loaded machine).
  std::unique_ptr<testing::ServerProcess> restarted =
      testing::StartServerOrFail({}, server->port());
  ASSERT_NE(restarted, nullptr);
  absl::Status reconnected = env->Reconnect();
  for (int tries = 1; tries < 10 && !reconnected.ok(); ++tries) reconnected = env->Reconnect();
  ASSERT_TRUE(reconnected.ok()) << reconnected;
  EXPECT_TRUE(env->Reset(0).ok());
}

TEST(RemoteEnvReconnectTest, ReconnectReplacesTheEnvironmentOfAServerThatStillHasIt) {
  // Room for one environment: the new one fits only if the old one was closed.
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail({"--max_envs=1"});
  ASSERT_NE(server, nullptr);
  std::shared_ptr<grpc::Channel> channel = ChannelTo(*server);
  std::unique_ptr<RemoteEnv> env = *RemoteEnv::Make(channel, "Taxi-v3");
  ASSERT_TRUE(env->Reset(0).ok());
  const std::string old_handle = env->handle();
  ASSERT_TRUE(env->Reconnect().ok());
  EXPECT_NE(env->handle(), old_handle);
  ASSERT_TRUE(env->Reset(0).ok());
  EXPECT_TRUE(env->Step(int64_t{1}).ok());
  EXPECT_EQ(RemoteEnv::Make(channel, "Taxi-v3").status().code(),
            absl::StatusCode::kResourceExhausted);
  // A closed environment stays closed.
  ASSERT_TRUE(env->Close().ok());
  EXPECT_EQ(env->Reconnect().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(server->Stop(), 0);
}

TEST(RemoteVectorEnvReconnectTest, ReconnectMakesTheCopiesAgain) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  std::unique_ptr<RemoteVectorEnv> envs =
      *RemoteVectorEnv::Make(ChannelTo(*server), "CartPole-v1", 3, {},
                             {.autoreset_mode = AutoresetMode::kSameStep, .timeout = kLongTimeout});
  absl::StatusOr<VectorResetResult> first = envs->Reset(7);
  ASSERT_TRUE(first.ok()) << first.status();
  const Tensor push_left = Tensor::Vector(std::vector<int64_t>{0, 0, 0});
  ASSERT_TRUE(envs->Step(push_left).ok());
  server->Kill();
  ASSERT_EQ(envs->Step(push_left).status().code(), absl::StatusCode::kUnavailable);

  auto [reconnected, restarted] =
      ReconnectAcrossRestart([&envs] { return envs->Reconnect(); }, server->port());
  ASSERT_NE(restarted, nullptr);
  ASSERT_TRUE(reconnected.ok()) << reconnected;
  EXPECT_EQ(envs->num_envs(), 3);
  EXPECT_EQ(envs->autoreset_mode(), AutoresetMode::kSameStep);
  // The same seeds start the copies where they started on the first server.
  absl::StatusOr<VectorResetResult> again = envs->Reset(7);
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(again->observations, first->observations);
  absl::StatusOr<VectorStepResult> step = envs->Step(push_left);
  ASSERT_TRUE(step.ok()) << step.status();
  EXPECT_EQ(step->rewards, std::vector<double>(3, 1.0));
  EXPECT_EQ(restarted->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::client
