// The server's limits over the wire, each refused with RESOURCE_EXHAUSTED and a message naming
// its flag, with the server going on: environments per client, copies per vector environment,
// open Session streams, and the size of a request.
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "client_cpp/session_stream.h"
#include "tests/integration/server_process.h"
#include "tests/integration/start_server.h"
#include "tests/scratch_dir.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

constexpr char kAlice[] = "alice-0123456789abcdef0123456789";
constexpr char kBob[] = "bob-0123456789abcdef0123456789ab";

TEST(ServerLimitsTest, EachTokenHoldsAtMostItsShareOfEnvironments) {
  const testing::ScratchDir dir("gymrpc_limits_test");
  const std::string tokens = dir.Path("tokens");
  std::ofstream(tokens) << kAlice << "\n" << kBob << "\n";
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--auth_token_file=" + tokens, "--max_envs_per_client=2"});
  ASSERT_NE(server, nullptr);
  auto alice = MakeChannel(server->target(), {.auth_token = kAlice});
  auto bob = MakeChannel(server->target(), {.auth_token = kBob});
  absl::StatusOr<std::unique_ptr<RemoteEnv>> first = RemoteEnv::Make(alice, "Taxi-v3");
  absl::StatusOr<std::unique_ptr<RemoteEnv>> second = RemoteEnv::Make(alice, "Taxi-v3");
  ASSERT_TRUE(first.ok() && second.ok());
  absl::StatusOr<std::unique_ptr<RemoteEnv>> third = RemoteEnv::Make(alice, "Taxi-v3");
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(third.status().message()), HasSubstr("--max_envs_per_client"));
  // A vector environment counts its copies.
  absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> three = RemoteVectorEnv::Make(bob, "Taxi-v3", 3);
  EXPECT_EQ(three.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(RemoteVectorEnv::Make(bob, "Taxi-v3", 2).ok());
  // Closing frees a place; the others' environments go on.
  ASSERT_TRUE((*first)->Close().ok());
  EXPECT_TRUE(RemoteEnv::Make(alice, "Taxi-v3").ok());
  EXPECT_TRUE((*second)->Reset(0).ok());
  EXPECT_EQ(server->Stop(), 0);
}

TEST(ServerLimitsTest, VectorCopiesOpenStreamsAndRequestSizeAreBounded) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail(
      {"--max_vector_copies=8", "--max_streams=2", "--max_message_bytes=4096"});
  ASSERT_NE(server, nullptr);
  auto channel = MakeChannel(server->target());

  absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> nine =
      RemoteVectorEnv::Make(channel, "CartPole-v1", 9);
  EXPECT_EQ(nine.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(nine.status().message()), HasSubstr("--max_vector_copies"));
  EXPECT_TRUE(RemoteVectorEnv::Make(channel, "CartPole-v1", 8).ok());

  // A kwarg of 10 KB makes a request over 4 KB.
  const Struct huge = {{"map_name", std::string(10000, 'x')}};
  absl::StatusOr<std::unique_ptr<RemoteEnv>> too_big = RemoteEnv::Make(channel, "Taxi-v3", huge);
  EXPECT_EQ(too_big.status().code(), absl::StatusCode::kResourceExhausted) << too_big.status();

  std::unique_ptr<RemoteEnv> env = *RemoteEnv::Make(channel, "Taxi-v3");
  auto stub = v1::EnvService::NewStub(channel);
  v1::SessionRequest reset;
  reset.mutable_reset()->set_handle(env->handle());
  v1::SessionResponse response;
  const auto timeout = std::chrono::seconds(10);
  auto first = std::make_unique<SessionStream>(*stub);
  SessionStream second(*stub);
  ASSERT_TRUE(first->Call(reset, &response, timeout).ok());
  ASSERT_TRUE(second.Call(reset, &response, timeout).ok());
  {
    SessionStream third(*stub);
    const absl::Status refused = third.Call(reset, &response, timeout);
    EXPECT_EQ(refused.code(), absl::StatusCode::kResourceExhausted) << refused;
    EXPECT_THAT(std::string(refused.message()), HasSubstr("--max_streams"));
  }
  // Ending a stream frees its place, once the server has seen it end.
  first.reset();
  bool reopened = false;
  for (int attempt = 0; attempt < 100 && !reopened; ++attempt) {
    SessionStream again(*stub);
    reopened = again.Call(reset, &response, timeout).ok();
    if (!reopened) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(reopened);
  EXPECT_TRUE(env->Reset(0).ok());
  EXPECT_EQ(server->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::client
