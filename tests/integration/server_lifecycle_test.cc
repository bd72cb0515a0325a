// The daemon's life: the listening line, health and reflection, idle environments closed after
// their timeout (never before), and a SIGTERM that drains and exits 0.
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "client_cpp/remote_env.h"
#include "client_cpp/session_stream.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "grpc/reflection/v1alpha/reflection.grpc.pb.h"
#include "tests/integration/server_process.h"
#include "tests/integration/start_server.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

std::shared_ptr<grpc::Channel> ChannelTo(const testing::ServerProcess& server) {
  return grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials());
}

TEST(ServerLifecycleTest, ReportsTheRealPortAndServesHealth) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  EXPECT_THAT(server->target(), ::testing::MatchesRegex("127\\.0\\.0\\.1:[1-9][0-9]*"));
  auto health = grpc::health::v1::Health::NewStub(ChannelTo(*server));
  grpc::ClientContext context;
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  ASSERT_TRUE(health->Check(&context, request, &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST(ServerLifecycleTest, HealthNamesTheServicesItKnows) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  auto health = grpc::health::v1::Health::NewStub(ChannelTo(*server));
  grpc::ClientContext context;
  grpc::health::v1::HealthCheckRequest request;
  request.set_service("gymrpc.v1.EnvService");
  grpc::health::v1::HealthCheckResponse response;
  ASSERT_TRUE(health->Check(&context, request, &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  grpc::ClientContext unknown_context;
  request.set_service("no.such.Service");
  const grpc::Status unknown = health->Check(&unknown_context, request, &response);
  EXPECT_EQ(unknown.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(unknown.error_message(), HasSubstr("no.such.Service"));
}

TEST(ServerLifecycleTest, HealthSaysNotServingWhileDraining) {
  // A drain long enough to be seen; the Watch stream says when it starts.
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--drain_seconds=5"});
  ASSERT_NE(server, nullptr);
  auto health = grpc::health::v1::Health::NewStub(ChannelTo(*server));
  grpc::ClientContext watch_context;
  grpc::health::v1::HealthCheckRequest request;
  auto watch = health->Watch(&watch_context, request);
  grpc::health::v1::HealthCheckResponse update;
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), grpc::health::v1::HealthCheckResponse::SERVING);

  int exit_code = -1;
  std::thread stopper([&] { exit_code = server->Stop(); });
  ASSERT_TRUE(watch->Read(&update));
  EXPECT_EQ(update.status(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  grpc::ClientContext check_context;
  grpc::health::v1::HealthCheckResponse checked;
  ASSERT_TRUE(health->Check(&check_context, request, &checked).ok());
  EXPECT_EQ(checked.status(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  // The server ends the stream when it stops.
  EXPECT_FALSE(watch->Read(&update));
  EXPECT_EQ(watch->Finish().error_code(), grpc::StatusCode::UNAVAILABLE);
  stopper.join();
  EXPECT_EQ(exit_code, 0);
}

TEST(ServerLifecycleTest, ReflectionListsTheService) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  auto reflection = grpc::reflection::v1alpha::ServerReflection::NewStub(ChannelTo(*server));
  grpc::ClientContext context;
  auto stream = reflection->ServerReflectionInfo(&context);
  grpc::reflection::v1alpha::ServerReflectionRequest request;
  request.set_list_services("");
  ASSERT_TRUE(stream->Write(request));
  stream->WritesDone();
  grpc::reflection::v1alpha::ServerReflectionResponse response;
  ASSERT_TRUE(stream->Read(&response));
  std::vector<std::string> names;
  for (const auto& service : response.list_services_response().service()) {
    names.push_back(service.name());
  }
  EXPECT_THAT(names, ::testing::Contains("gymrpc.v1.EnvService"));
  EXPECT_TRUE(stream->Finish().ok());
}

TEST(ServerLifecycleTest, IdleEnvironmentsAreClosedAfterTheTimeoutNotBefore) {
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--idle_timeout_seconds=2"});
  ASSERT_NE(server, nullptr);
  std::unique_ptr<RemoteEnv> kept = *RemoteEnv::Make(ChannelTo(*server), "Taxi-v3");
  std::unique_ptr<RemoteEnv> left = *RemoteEnv::Make(ChannelTo(*server), "Taxi-v3");
  // Calls every 0.5 s keep `kept` alive past the timeout; `left` gets none for 4 s.
  for (int i = 0; i < 8; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ASSERT_TRUE(kept->Reset(0).ok()) << "after " << (i + 1) * 0.5 << " s";
  }
  absl::StatusOr<ResetResult> reset = left->Reset(0);
  EXPECT_EQ(reset.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(reset.status().message()), HasSubstr("without a call"));
}

// Unary calls and Session streams alike: a call in flight finishes, later ones get UNAVAILABLE.
class SigtermTest : public ::testing::TestWithParam<bool> {};

TEST_P(SigtermTest, SigtermDrainsAndExitsZero) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  std::shared_ptr<grpc::Channel> channel = ChannelTo(*server);
  std::unique_ptr<RemoteEnv> env =
      *RemoteEnv::Make(channel, "Taxi-v3", {}, {.streaming = GetParam()});
  ASSERT_TRUE(env->Reset(0).ok());
  std::atomic<bool> stop = false;
  std::atomic<int> ok_steps = 0;
  std::atomic<int> unexpected = 0;
  std::string unexpected_error;
  std::thread stepper([&] {
    while (!stop) {
      absl::StatusOr<StepResult> step = env->Step(int64_t{1});
      if (step.ok()) {
        ++ok_steps;
        if (step->truncated) env->Reset().IgnoreError();
      } else if (step.status().code() == absl::StatusCode::kUnavailable) {
        return;  // The server stopped taking calls.
      } else if (unexpected++ == 0) {
        unexpected_error = step.status().ToString();
      }
    }
  });
  while (ok_steps < 50) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(server->Stop(), 0);
  stop = true;
  stepper.join();
  EXPECT_EQ(unexpected, 0) << unexpected_error;
  EXPECT_EQ(env->Step(int64_t{1}).status().code(), absl::StatusCode::kUnavailable);
}

INSTANTIATE_TEST_SUITE_P(UnaryAndStreaming, SigtermTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& param) {
                           return param.param ? "Streaming" : "Unary";
                         });

TEST(ServerLifecycleTest, AnIdleSessionStreamIsEndedByTheDrain) {
  // Without the drain ending it, an idle stream would last until the shutdown grace ran out
  // and then end CANCELLED.
  std::unique_ptr<testing::ServerProcess> server =
      testing::StartServerOrFail({"--drain_seconds=0", "--shutdown_grace_seconds=60"});
  ASSERT_NE(server, nullptr);
  std::shared_ptr<grpc::Channel> channel = ChannelTo(*server);
  std::unique_ptr<RemoteEnv> env = *RemoteEnv::Make(channel, "Taxi-v3");
  auto stub = v1::EnvService::NewStub(channel);
  SessionStream stream(*stub);
  v1::SessionRequest reset;
  reset.mutable_reset()->set_handle(env->handle());
  v1::SessionResponse response;
  ASSERT_TRUE(stream.Call(reset, &response, std::chrono::seconds(10)).ok());
  EXPECT_EQ(server->Stop(), 0);
  const absl::Status after = stream.Call(reset, &response, std::chrono::seconds(10));
  EXPECT_EQ(after.code(), absl::StatusCode::kUnavailable) << after;
  EXPECT_THAT(after.message(), ::testing::HasSubstr("shutting down"));
}

TEST(ServerLifecycleTest, BadFlagsAndBusyPortsFailToStart) {
  EXPECT_FALSE(testing::ServerProcess::Start({"--max_envs=0"}).ok());
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_NE(server, nullptr);
  const std::string port = server->target().substr(server->target().rfind(':') + 1);
  EXPECT_FALSE(testing::ServerProcess::Start({"--port=" + port}).ok());
}

}  // namespace
}  // namespace gymrpc::client
