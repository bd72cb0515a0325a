// The server's limits over the wire, each refused with RESOURCE_EXHAUSTED and a message naming
// its flag, with the server going on and nothing changed: environments per client, the bytes
// environments cost in total and per client, copies per vector environment, open Session
// streams in total and per client, and the size of a request (answered inside a Session
// stream, which goes on); and silent Session streams ended after their idle timeout.
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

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
constexpr char kCarol[] = "carol-0123456789abcdef0123456789";
constexpr auto kTimeout = std::chrono::seconds(10);

// A token file of alice, bob and carol in `dir`, as the flag that names it.
std::string TokenFlag(const testing::ScratchDir& dir) {
  const std::string tokens = dir.Path("tokens");
  std::ofstream(tokens) << kAlice << "\n" << kBob << "\n" << kCarol << "\n";
  return "--auth_token_file=" + tokens;
}

// A 100x100 GridWorld with four-way slip, which holds 6.7 MB once its transition model is built
// (GridWorldHeldBytes): what one 10 KB request could make the server hold.
Struct BigGridWorld() {
  std::vector<std::string> rows(100, std::string(100, '.'));
  rows.front().front() = 'S';
  rows.back().back() = 'G';
  Struct kwargs;
  kwargs["map"] = List(rows.begin(), rows.end());
  kwargs["slip"] = List{0.7, 0.1, 0.1, 0.1};
  return kwargs;
}

v1::SessionRequest ResetRequest(const std::string& handle) {
  v1::SessionRequest request;
  request.mutable_reset()->set_handle(handle);
  return request;
}

// One Session stream driven by hand, to wait for its end without sending anything.
class RawSession {
 public:
  explicit RawSession(v1::EnvService::Stub& stub)
      : stream_(stub.AsyncSession(&context_, &queue_, Tag(kStart))) {
    Await(kStart);
  }
  ~RawSession() {
    context_.TryCancel();
    queue_.Shutdown();
    void* tag = nullptr;
    bool ok = false;
    while (queue_.Next(&tag, &ok)) {
    }
  }

  // Sends `request` and reads its answer; false when the stream ended instead.
  bool Call(const v1::SessionRequest& request, v1::SessionResponse* response) {
    stream_->Write(request, Tag(kWrite));
    if (!Await(kWrite)) return false;
    return Read(response, std::chrono::seconds(30));
  }
  // Reads the next answer, or the end of the stream (false), waiting up to `timeout`.
  bool Read(v1::SessionResponse* response, std::chrono::seconds timeout) {
    stream_->Read(response, Tag(kRead));
    return Await(kRead, timeout);
  }
  // The stream's status, once it has ended.
  grpc::Status Finish() {
    grpc::Status status;
    stream_->Finish(&status, Tag(kFinish));
    Await(kFinish);
    return status;
  }

 private:
  enum Operation : uintptr_t { kStart = 1, kWrite, kRead, kFinish };
  static void* Tag(Operation operation) { return reinterpret_cast<void*>(operation); }
  // Waits for `operation`'s completion; its ok, or false when it did not come in `timeout`.
  bool Await(Operation operation, std::chrono::seconds timeout = std::chrono::seconds(30)) {
    void* tag = nullptr;
    bool ok = false;
    const auto deadline = std::chrono::system_clock::now() + timeout;
    while (queue_.AsyncNext(&tag, &ok, deadline) == grpc::CompletionQueue::GOT_EVENT) {
      if (tag == Tag(operation)) return ok;
    }
    return false;
  }

  grpc::ClientContext context_;
  grpc::CompletionQueue queue_;
  std::unique_ptr<grpc::ClientAsyncReaderWriter<v1::SessionRequest, v1::SessionResponse>> stream_;
};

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

TEST(ServerLimitsTest, EnvironmentsAreChargedWhatTheyCostInTotalAndPerToken) {
  const testing::ScratchDir dir("gymrpc_limits_test");
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail(
      {TokenFlag(dir), "--max_env_bytes=16777216", "--max_env_bytes_per_client=10485760"});
  ASSERT_NE(server, nullptr);
  auto alice = MakeChannel(server->target(), {.auth_token = kAlice});
  auto bob = MakeChannel(server->target(), {.auth_token = kBob});
  auto carol = MakeChannel(server->target(), {.auth_token = kCarol});
  absl::StatusOr<std::unique_ptr<RemoteEnv>> first =
      RemoteEnv::Make(alice, "GridWorld-v0", BigGridWorld());
  ASSERT_TRUE(first.ok()) << first.status();
  // Alice's second would hold 13.4 MB, over her 10 MiB.
  absl::StatusOr<std::unique_ptr<RemoteEnv>> second =
      RemoteEnv::Make(alice, "GridWorld-v0", BigGridWorld());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(second.status().message()), HasSubstr("--max_env_bytes_per_client"));
  // Bob's fits in his share and in the server's 16 MiB; then Carol's does not.
  absl::StatusOr<std::unique_ptr<RemoteEnv>> bobs =
      RemoteEnv::Make(bob, "GridWorld-v0", BigGridWorld());
  ASSERT_TRUE(bobs.ok()) << bobs.status();
  absl::StatusOr<std::unique_ptr<RemoteEnv>> carols =
      RemoteEnv::Make(carol, "GridWorld-v0", BigGridWorld());
  EXPECT_EQ(carols.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(std::string(carols.status().message()), HasSubstr("(--max_env_bytes)"));
  // A vector environment is charged for every copy (256 KiB a Taxi): 8 fit, 40 do not.
  absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> forty =
      RemoteVectorEnv::Make(carol, "Taxi-v3", 40);
  EXPECT_EQ(forty.status().code(), absl::StatusCode::kResourceExhausted);
  absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> eight =
      RemoteVectorEnv::Make(carol, "Taxi-v3", 8);
  ASSERT_TRUE(eight.ok()) << eight.status();
  // The refusals changed nothing: Alice's environment and its transition model work, and
  // closing it gives its bytes back.
  ASSERT_TRUE((*first)->Reset(0).ok());
  EXPECT_TRUE((*first)->Step(int64_t{1}).ok());
  absl::StatusOr<TransitionModel> model = (*first)->GetTransitionModel();
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_EQ(model->num_states(), 10000);
  ASSERT_TRUE((*first)->Close().ok());
  EXPECT_TRUE(RemoteEnv::Make(alice, "GridWorld-v0", BigGridWorld()).ok());
  EXPECT_TRUE((*eight)->Close().ok());
  EXPECT_EQ(server->Stop(), 0);
}

TEST(ServerLimitsTest, EachTokenHoldsAtMostItsShareOfStreams) {
  const testing::ScratchDir dir("gymrpc_limits_test");
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({TokenFlag(dir), "--max_streams_per_client=2"});
  ASSERT_NE(server, nullptr);
  auto alice = MakeChannel(server->target(), {.auth_token = kAlice});
  auto bob = MakeChannel(server->target(), {.auth_token = kBob});
  std::unique_ptr<RemoteEnv> alices = *RemoteEnv::Make(alice, "Taxi-v3");
  std::unique_ptr<RemoteEnv> bobs = *RemoteEnv::Make(bob, "Taxi-v3");
  auto alice_stub = v1::EnvService::NewStub(alice);
  auto bob_stub = v1::EnvService::NewStub(bob);
  v1::SessionResponse response;
  auto first = std::make_unique<SessionStream>(*alice_stub);
  SessionStream second(*alice_stub);
  ASSERT_TRUE(first->Call(ResetRequest(alices->handle()), &response, kTimeout).ok());
  ASSERT_TRUE(second.Call(ResetRequest(alices->handle()), &response, kTimeout).ok());
  {
    SessionStream third(*alice_stub);
    const absl::Status refused = third.Call(ResetRequest(alices->handle()), &response, kTimeout);
    EXPECT_EQ(refused.code(), absl::StatusCode::kResourceExhausted) << refused;
    EXPECT_THAT(std::string(refused.message()), HasSubstr("--max_streams_per_client"));
  }
  // Another token is not held back by Alice's streams.
  SessionStream bobs_stream(*bob_stub);
  EXPECT_TRUE(bobs_stream.Call(ResetRequest(bobs->handle()), &response, kTimeout).ok());
  // Ending a stream gives Alice a place back, once the server has seen it end.
  first.reset();
  bool reopened = false;
  for (int attempt = 0; attempt < 100 && !reopened; ++attempt) {
    SessionStream again(*alice_stub);
    reopened = again.Call(ResetRequest(alices->handle()), &response, kTimeout).ok();
    if (!reopened) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(reopened);
  EXPECT_EQ(server->Stop(), 0);
}

TEST(ServerLimitsTest, SilentStreamsEndAfterTheIdleTimeoutAndFreeTheirPlaces) {
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--stream_idle_timeout_seconds=1", "--max_streams=2"});
  ASSERT_NE(server, nullptr);
  auto channel = MakeChannel(server->target());
  std::unique_ptr<RemoteEnv> env = *RemoteEnv::Make(channel, "Taxi-v3");
  auto stub = v1::EnvService::NewStub(channel);
  // One stream answers twice, then falls silent; the other never says a word. Together they
  // hold every place.
  RawSession talker(*stub);
  v1::SessionResponse response;
  ASSERT_TRUE(talker.Call(ResetRequest(env->handle()), &response));
  ASSERT_TRUE(talker.Call(ResetRequest(""), &response));
  RawSession silent(*stub);
  {
    SessionStream third(*stub);
    EXPECT_EQ(third.Call(ResetRequest(env->handle()), &response, kTimeout).code(),
              absl::StatusCode::kResourceExhausted);
  }
  // Each ends on its own within the timeout and a sweep (bounded wait: 30 s on a loaded
  // machine), with DEADLINE_EXCEEDED naming the flag.
  for (RawSession* stream : {&talker, &silent}) {
    EXPECT_FALSE(stream->Read(&response, std::chrono::seconds(30)));
    const grpc::Status ended = stream->Finish();
    EXPECT_EQ(ended.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << ended.error_message();
    EXPECT_THAT(ended.error_message(), HasSubstr("--stream_idle_timeout_seconds"));
  }
  // Their places are free again.
  bool opened = false;
  for (int attempt = 0; attempt < 100 && !opened; ++attempt) {
    SessionStream again(*stub);
    opened = again.Call(ResetRequest(env->handle()), &response, kTimeout).ok();
    if (!opened) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(opened);
  EXPECT_EQ(server->Stop(), 0);
}

TEST(ServerLimitsTest, AnOversizedRequestInAStreamIsAnsweredInItAndTheStreamGoesOn) {
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--max_message_bytes=4096"});
  ASSERT_NE(server, nullptr);
  auto channel = MakeChannel(server->target());
  std::unique_ptr<RemoteEnv> env = *RemoteEnv::Make(channel, "Taxi-v3");
  auto stub = v1::EnvService::NewStub(channel);
  SessionStream stream(*stub);
  v1::SessionResponse response;
  ASSERT_TRUE(stream.Call(ResetRequest(env->handle()), &response, kTimeout).ok());
  // A step of 6 KB, over the 4 KB limit (and under twice it, which gRPC would refuse unread).
  v1::SessionRequest huge;
  v1::Tensor* action = huge.mutable_step()->mutable_action();
  action->set_dtype(v1::DTYPE_UINT8);
  action->add_shape(6000);
  action->set_uint8_values(std::string(6000, 'x'));
  const absl::Status refused = stream.Call(huge, &response, kTimeout);
  EXPECT_EQ(refused.code(), absl::StatusCode::kResourceExhausted) << refused;
  EXPECT_THAT(std::string(refused.message()), HasSubstr("(--max_message_bytes)"));
  EXPECT_FALSE(stream.broken());
  v1::SessionRequest step;
  step.mutable_step()->mutable_action()->set_dtype(v1::DTYPE_INT64);
  step.mutable_step()->mutable_action()->add_int64_values(0);
  EXPECT_TRUE(stream.Call(step, &response, kTimeout).ok());
  EXPECT_TRUE(response.has_step());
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

  // A kwarg of 6 KB makes a request over 4 KB, which the server reads and refuses naming the
  // flag; one of 10 KB, over twice the limit, gRPC refuses before reading it.
  const Struct large = {{"map_name", std::string(6000, 'x')}};
  absl::StatusOr<std::unique_ptr<RemoteEnv>> too_big = RemoteEnv::Make(channel, "Taxi-v3", large);
  EXPECT_EQ(too_big.status().code(), absl::StatusCode::kResourceExhausted) << too_big.status();
  EXPECT_THAT(std::string(too_big.status().message()), HasSubstr("(--max_message_bytes)"));
  const Struct huge = {{"map_name", std::string(10000, 'x')}};
  absl::StatusOr<std::unique_ptr<RemoteEnv>> far_too_big =
      RemoteEnv::Make(channel, "Taxi-v3", huge);
  EXPECT_EQ(far_too_big.status().code(), absl::StatusCode::kResourceExhausted)
      << far_too_big.status();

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
