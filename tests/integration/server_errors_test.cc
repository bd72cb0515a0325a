// Every error of DESIGN.md's table that the foundation can produce, over the wire: the right
// gRPC code, a message that names the problem, and nothing changed by the failed call.
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "client_cpp/remote_env.h"
#include "gymrpc/v1/env_service.grpc.pb.h"
#include "tests/integration/server_process.h"
#include "wire/convert.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

class ServerErrorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server =
        testing::ServerProcess::Start({"--max_envs=4"});
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    channel_ = grpc::CreateChannel(server_->target(), grpc::InsecureChannelCredentials());
    stub_ = v1::EnvService::NewStub(channel_);
  }

  std::unique_ptr<RemoteEnv> MakeTaxi() {
    absl::StatusOr<std::unique_ptr<RemoteEnv>> env =
        RemoteEnv::Make(channel_, "Taxi-v3", {}, {.render_mode = "ansi"});
    EXPECT_TRUE(env.ok()) << env.status();
    return env.ok() ? std::move(*env) : nullptr;
  }

  // A raw Step, for requests the client library would never build.
  grpc::Status RawStep(const v1::StepRequest& request) {
    grpc::ClientContext context;
    v1::StepResponse response;
    return stub_->Step(&context, request, &response);
  }

  std::unique_ptr<testing::ServerProcess> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::EnvService::Stub> stub_;
};

void ExpectError(const absl::Status& status, absl::StatusCode code, const std::string& words) {
  EXPECT_EQ(status.code(), code) << status;
  EXPECT_THAT(std::string(status.message()), HasSubstr(words));
}

TEST_F(ServerErrorsTest, UnknownIdsAndHandlesAreNotFound) {
  ExpectError(RemoteEnv::Make(channel_, "Taxi-v2").status(), absl::StatusCode::kNotFound,
              "versions of Taxi here: Taxi-v3");
  ExpectError(RemoteEnv::Make(channel_, "Chess-v0").status(), absl::StatusCode::kNotFound,
              "registered ids:");
  ExpectError(RemoteEnv::Make(channel_, "").status(), absl::StatusCode::kInvalidArgument,
              "env_id is empty");
  v1::StepRequest request;
  request.set_handle("0123456789abcdef0123456789abcdef");
  wire::TensorToProto(Tensor::Scalar(int64_t{0}), request.mutable_action());
  ExpectError(wire::FromGrpcStatus(RawStep(request)), absl::StatusCode::kNotFound,
              "no environment has handle");
}

TEST_F(ServerErrorsTest, AClosedHandleIsNotFound) {
  std::unique_ptr<RemoteEnv> env = MakeTaxi();
  ASSERT_NE(env, nullptr);
  const std::string handle = env->handle();
  ASSERT_TRUE(env->Close().ok());
  v1::StepRequest request;
  request.set_handle(handle);
  wire::TensorToProto(Tensor::Scalar(int64_t{0}), request.mutable_action());
  ExpectError(wire::FromGrpcStatus(RawStep(request)), absl::StatusCode::kNotFound, "is closed");
}

TEST_F(ServerErrorsTest, BadKwargsAndRenderModesAreInvalidArguments) {
  ExpectError(RemoteEnv::Make(channel_, "GridWorld-v0", {{"slipery", true}}).status(),
              absl::StatusCode::kInvalidArgument, "unknown kwarg 'slipery'");
  ExpectError(RemoteEnv::Make(channel_, "GridWorld-v0", {{"preset", 3}}).status(),
              absl::StatusCode::kInvalidArgument, "'preset' must be a string");
  ExpectError(RemoteEnv::Make(channel_, "GridWorld-v0", {{"preset", "9x9"}}).status(),
              absl::StatusCode::kInvalidArgument, "'preset' must be one of");
  ExpectError(RemoteEnv::Make(channel_, "GridWorld-v0", {}, {.render_mode = "rgb_array"}).status(),
              absl::StatusCode::kInvalidArgument, "render_mode 'rgb_array' is not declared");
  ExpectError(RemoteEnv::Make(channel_, "Taxi-v3", {}, {.max_episode_steps = -5}).status(),
              absl::StatusCode::kInvalidArgument, "max_episode_steps");
}

TEST_F(ServerErrorsTest, BadActionsAreRefusedAndChangeNothing) {
  std::unique_ptr<RemoteEnv> env = MakeTaxi();
  ASSERT_NE(env, nullptr);
  ASSERT_TRUE(env->Reset(3).ok());
  const std::string before = std::get<std::string>(*env->Render());

  ExpectError(env->Step(int64_t{6}).status(), absl::StatusCode::kInvalidArgument,
              "action 6 is outside Discrete(6)");
  ExpectError(env->Step(int64_t{-1}).status(), absl::StatusCode::kInvalidArgument, "outside");
  ExpectError(env->Step(Tensor::Scalar(1.0)).status(), absl::StatusCode::kInvalidArgument,
              "dtype float64");
  ExpectError(env->Step(Tensor::Scalar(std::numeric_limits<double>::quiet_NaN())).status(),
              absl::StatusCode::kInvalidArgument, "dtype float64");
  ExpectError(env->Step(Tensor::Vector(std::vector<int64_t>{1, 2})).status(),
              absl::StatusCode::kInvalidArgument, "shape (2,)");

  v1::StepRequest request;
  request.set_handle(env->handle());
  ExpectError(wire::FromGrpcStatus(RawStep(request)), absl::StatusCode::kInvalidArgument,
              "action is missing");
  request.mutable_action()->set_dtype(v1::DTYPE_INT64);
  request.mutable_action()->add_int64_values(1);
  request.mutable_action()->add_int64_values(2);
  ExpectError(wire::FromGrpcStatus(RawStep(request)), absl::StatusCode::kInvalidArgument,
              "carries 2 values");
  request.mutable_action()->clear_dtype();
  ExpectError(wire::FromGrpcStatus(RawStep(request)), absl::StatusCode::kInvalidArgument,
              "no dtype");

  // Nothing moved, and the environment goes on.
  EXPECT_EQ(std::get<std::string>(*env->Render()), before);
  EXPECT_TRUE(env->Step(int64_t{1}).ok());
}

TEST_F(ServerErrorsTest, BadContinuousActionsAreRefusedAndChangeNothing) {
  absl::StatusOr<std::unique_ptr<RemoteEnv>> made = RemoteEnv::Make(channel_, "Pendulum-v1");
  ASSERT_TRUE(made.ok()) << made.status();
  RemoteEnv& env = **made;
  const Tensor start = env.Reset(1)->observation;
  const double inf = std::numeric_limits<double>::infinity();
  auto action = [](double a) { return Tensor::Vector(std::vector<double>{a}); };
  ExpectError(env.Step(action(std::nan(""))).status(), absl::StatusCode::kInvalidArgument,
              "action[0] is NaN");
  ExpectError(env.Step(action(inf)).status(), absl::StatusCode::kInvalidArgument,
              "action[0] is infinite");
  ExpectError(env.Step(action(2.5)).status(), absl::StatusCode::kInvalidArgument,
              "outside Box(-2, 2, (1,), float32)");
  ExpectError(env.Step(Tensor::Vector(std::vector<double>{0.0, 0.0})).status(),
              absl::StatusCode::kInvalidArgument, "needs shape (1,)");
  ExpectError(env.Step(Tensor::Vector(std::vector<int64_t>{1})).status(),
              absl::StatusCode::kInvalidArgument, "float32 or float64");
  // The refused steps did not move the pendulum: a fresh reset-and-step agrees with this one.
  absl::StatusOr<StepResult> step = env.Step(action(0.5));
  ASSERT_TRUE(step.ok()) << step.status();
  absl::StatusOr<std::unique_ptr<RemoteEnv>> twin = RemoteEnv::Make(channel_, "Pendulum-v1");
  ASSERT_EQ((*twin)->Reset(1)->observation, start);
  EXPECT_EQ((*twin)->Step(action(0.5))->observation, step->observation);
}

TEST_F(ServerErrorsTest, OrderMistakesAreFailedPreconditions) {
  std::unique_ptr<RemoteEnv> env = MakeTaxi();
  ASSERT_NE(env, nullptr);
  ExpectError(env->Step(int64_t{0}).status(), absl::StatusCode::kFailedPrecondition,
              "before Reset");
  ExpectError(env->Render().status(), absl::StatusCode::kFailedPrecondition, "before Reset");
  absl::StatusOr<std::unique_ptr<RemoteEnv>> silent = RemoteEnv::Make(channel_, "Taxi-v3");
  ASSERT_TRUE(silent.ok());
  ASSERT_TRUE((*silent)->Reset(0).ok());
  ExpectError((*silent)->Render().status(), absl::StatusCode::kFailedPrecondition,
              "render_mode one of: ansi");

  // North never ends a Taxi episode, so 200 of them reach the time limit.
  ASSERT_TRUE(env->Reset(0).ok());
  absl::StatusOr<StepResult> step;
  for (int t = 0; t < 200; ++t) {
    step = env->Step(int64_t{1});
    ASSERT_TRUE(step.ok()) << step.status();
  }
  EXPECT_TRUE(step->truncated);
  ExpectError(env->Step(int64_t{1}).status(), absl::StatusCode::kFailedPrecondition,
              "already ended (truncated after 200 steps)");
  EXPECT_TRUE(env->Reset().ok());
  EXPECT_TRUE(env->Step(int64_t{1}).ok());
}

TEST_F(ServerErrorsTest, BadResetOptionsAreInvalidArguments) {
  std::unique_ptr<RemoteEnv> env = MakeTaxi();
  ASSERT_NE(env, nullptr);
  ExpectError(env->Reset(0, {{"start_state", 5}}).status(), absl::StatusCode::kInvalidArgument,
              "start_state");
  // The refused reset did not start an episode.
  ExpectError(env->Step(int64_t{0}).status(), absl::StatusCode::kFailedPrecondition,
              "before Reset");
}

// The contract's rule for null: a kwarg given as null takes its default, as Python's None
// does; a reset option given as null is refused, as Gymnasium's float(None) refuses it.
TEST_F(ServerErrorsTest, ANullKwargTakesItsDefaultAndANullOptionIsRefused) {
  absl::StatusOr<std::unique_ptr<RemoteEnv>> nulls = RemoteEnv::Make(
      channel_, "GridWorld-v0", {{"preset", Value()}, {"map", Value()}, {"slip", Value()}});
  ASSERT_TRUE(nulls.ok()) << nulls.status();
  EXPECT_EQ((*nulls)->observation_space(), Space::Discrete(12));  // the 3x4 preset
  absl::StatusOr<std::unique_ptr<RemoteEnv>> cart_pole = RemoteEnv::Make(channel_, "CartPole-v1");
  ASSERT_TRUE(cart_pole.ok()) << cart_pole.status();
  ExpectError((*cart_pole)->Reset(0, {{"low", Value()}}).status(),
              absl::StatusCode::kInvalidArgument, "reset option 'low' must be a double, got null");
}

TEST_F(ServerErrorsTest, LimitsAreResourceExhausted) {
  std::vector<std::unique_ptr<RemoteEnv>> envs;
  for (int i = 0; i < 4; ++i) envs.push_back(MakeTaxi());
  ExpectError(RemoteEnv::Make(channel_, "Taxi-v3").status(), absl::StatusCode::kResourceExhausted,
              "maximum of 4 live environments");
  ASSERT_TRUE(envs.back()->Close().ok());
  EXPECT_TRUE(RemoteEnv::Make(channel_, "Taxi-v3").ok());

  // A message over the server's --max_message_bytes, 4 MiB by default.
  v1::StepRequest request;
  request.set_handle(envs.front()->handle());
  request.mutable_action()->set_dtype(v1::DTYPE_UINT8);
  request.mutable_action()->add_shape(5 << 20);
  request.mutable_action()->set_uint8_values(std::string(5 << 20, 'x'));
  const grpc::Status too_large = RawStep(request);
  EXPECT_EQ(too_large.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(too_large.error_message(), HasSubstr("(--max_message_bytes)"));
}

TEST_F(ServerErrorsTest, OneClientsMistakesLeaveAnotherClientsEpisodeIntact) {
  std::unique_ptr<RemoteEnv> bystander = MakeTaxi();
  std::unique_ptr<RemoteEnv> reference = MakeTaxi();
  std::unique_ptr<RemoteEnv> clumsy = MakeTaxi();
  ASSERT_TRUE(bystander && reference && clumsy);
  ASSERT_TRUE(bystander->Reset(11).ok());
  ASSERT_TRUE(reference->Reset(11).ok());
  for (int t = 0; t < 40; ++t) {
    EXPECT_FALSE(clumsy->Step(int64_t{99}).ok());
    EXPECT_FALSE(clumsy->Step(Tensor::Scalar(std::nan(""))).ok());
    const int64_t action = t % 4;
    absl::StatusOr<StepResult> a = bystander->Step(action);
    absl::StatusOr<StepResult> b = reference->Step(action);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->observation, b->observation);
  }
}

}  // namespace
}  // namespace gymrpc::client
