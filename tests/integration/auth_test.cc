// Token authentication over the wire: a server started with --auth_token_file refuses calls
// without one of its tokens (UNAUTHENTICATED), and an environment answers only the token that
// made it (PERMISSION_DENIED for another, over unary calls and Session streams alike), while
// health checks need no token.
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <string>

#include "client_cpp/channel.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/session_stream.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "tests/integration/server_process.h"
#include "tests/scratch_dir.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

constexpr char kAlice[] = "alice-0123456789abcdef0123456789";
constexpr char kBob[] = "bob-0123456789abcdef0123456789ab";

class AuthTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir("gymrpc_auth_test");
    const std::string path = dir_->Path("tokens");
    std::ofstream(path) << "# two trainers\n" << kAlice << "\n" << kBob << "\n";
    absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server =
        testing::ServerProcess::Start({"--auth_token_file=" + path});
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server).release();
  }
  static void TearDownTestSuite() {
    if (server_ != nullptr) {
      EXPECT_EQ(server_->Stop(), 0);
    }
    delete server_;
    server_ = nullptr;
    delete dir_;
    dir_ = nullptr;
  }

  static std::shared_ptr<grpc::Channel> ChannelWith(const std::string& token) {
    return MakeChannel(server_->target(), {.auth_token = token});
  }

  inline static testing::ServerProcess* server_ = nullptr;
  inline static testing::ScratchDir* dir_ = nullptr;
};

TEST_F(AuthTest, CallsWithoutAKnownTokenAreUnauthenticated) {
  for (const std::string& token : {std::string(), std::string(kAlice) + "x"}) {
    absl::StatusOr<std::unique_ptr<RemoteEnv>> env = RemoteEnv::Make(ChannelWith(token), "Taxi-v3");
    EXPECT_EQ(env.status().code(), absl::StatusCode::kUnauthenticated) << token;
    absl::StatusOr<std::vector<v1::EnvSpec>> listed = ListEnvs(ChannelWith(token));
    EXPECT_EQ(listed.status().code(), absl::StatusCode::kUnauthenticated);
  }
  absl::StatusOr<std::unique_ptr<RemoteEnv>> none = RemoteEnv::Make(ChannelWith(""), "Taxi-v3");
  EXPECT_THAT(std::string(none.status().message()), HasSubstr("authorization: Bearer"));
  // A stream without a token ends at once.
  auto stub = v1::EnvService::NewStub(ChannelWith(""));
  SessionStream stream(*stub);
  v1::SessionRequest request;
  request.mutable_reset()->set_handle("any");
  v1::SessionResponse response;
  EXPECT_EQ(stream.Call(request, &response, std::chrono::seconds(10)).code(),
            absl::StatusCode::kUnauthenticated);
}

TEST_F(AuthTest, AnEnvironmentAnswersOnlyTheTokenThatMadeIt) {
  for (bool streaming : {false, true}) {
    SCOPED_TRACE(streaming ? "streaming" : "unary");
    absl::StatusOr<std::unique_ptr<RemoteEnv>> alices =
        RemoteEnv::Make(ChannelWith(kAlice), "Taxi-v3", {}, {.streaming = streaming});
    ASSERT_TRUE(alices.ok()) << alices.status();
    ASSERT_TRUE((*alices)->Reset(7).ok());

    // Bob has the handle, but not the token.
    auto bob = v1::EnvService::NewStub(ChannelWith(kBob));
    v1::StepRequest step;
    step.set_handle((*alices)->handle());
    step.mutable_action()->set_dtype(v1::DTYPE_INT64);
    step.mutable_action()->add_int64_values(0);
    v1::StepResponse stepped;
    grpc::ClientContext step_context;
    const grpc::Status denied = bob->Step(&step_context, step, &stepped);
    EXPECT_EQ(denied.error_code(), grpc::StatusCode::PERMISSION_DENIED);
    EXPECT_THAT(denied.error_message(), HasSubstr("belongs to another client"));
    v1::CloseRequest close;
    close.set_handle((*alices)->handle());
    v1::CloseResponse closed;
    grpc::ClientContext close_context;
    EXPECT_EQ(bob->Close(&close_context, close, &closed).error_code(),
              grpc::StatusCode::PERMISSION_DENIED);
    SessionStream bobs_stream(*bob);
    v1::SessionRequest session_step;
    *session_step.mutable_step() = step;
    v1::SessionResponse session_response;
    EXPECT_EQ(bobs_stream.Call(session_step, &session_response, std::chrono::seconds(10)).code(),
              absl::StatusCode::kPermissionDenied);

    // Alice's environment is untouched: her first step is the first of the episode.
    absl::StatusOr<std::unique_ptr<RemoteEnv>> reference =
        RemoteEnv::Make(ChannelWith(kAlice), "Taxi-v3");
    ASSERT_TRUE(reference.ok());
    ASSERT_TRUE((*reference)->Reset(7).ok());
    absl::StatusOr<StepResult> mine = (*alices)->Step(int64_t{0});
    ASSERT_TRUE(mine.ok()) << mine.status();
    EXPECT_EQ(mine->observation, (*reference)->Step(int64_t{0})->observation);
    EXPECT_TRUE((*alices)->Close().ok());
  }
}

TEST_F(AuthTest, HealthChecksNeedNoToken) {
  auto health = grpc::health::v1::Health::NewStub(ChannelWith(""));
  grpc::ClientContext context;
  grpc::health::v1::HealthCheckRequest request;
  grpc::health::v1::HealthCheckResponse response;
  ASSERT_TRUE(health->Check(&context, request, &response).ok());
  EXPECT_EQ(response.status(), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST(AuthStartTest, AServerRefusesABadTokenFile) {
  const testing::ScratchDir dir("gymrpc_auth_start_test");
  const std::string path = dir.Path("short_tokens");
  std::ofstream(path) << "short\n";
  EXPECT_FALSE(testing::ServerProcess::Start({"--auth_token_file=" + path}).ok());
  EXPECT_FALSE(testing::ServerProcess::Start({"--auth_token_file=" + path + "_missing"}).ok());
}

}  // namespace
}  // namespace gymrpc::client
