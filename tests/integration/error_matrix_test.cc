// The error matrix: for every RPC, each way its request can be wrong, sent as a raw message the
// client library would never build, gets the code of the error table (README, "The RPCs") and
// a message naming the problem. After every refused call a bystander client's episode goes on
// exactly as an untouched one does, so no mistake reaches another client's environment.
#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "client_cpp/remote_env.h"
#include "gymrpc/v1/env_service.grpc.pb.h"
#include "tests/integration/server_process.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;
using Stub = v1::EnvService::Stub;

// Handles the cases work on, made fresh for each case.
struct Handles {
  std::string taxi;         // Taxi-v3, reset, rendering ansi
  std::string fresh_taxi;   // Taxi-v3, never reset
  std::string pendulum;     // Pendulum-v1, reset (Box actions)
  std::string cart_pole;    // CartPole-v1, reset, no transition model
  std::string vector_taxi;  // 2 copies of Taxi-v3, reset
};

struct Case {
  std::string name;
  std::function<grpc::Status(Stub&, const Handles&)> call;
  grpc::StatusCode code;
  std::string words;  // in the message
};

template <typename Request, typename Response>
grpc::Status Call(grpc::Status (Stub::*rpc)(grpc::ClientContext*, const Request&, Response*),
                  Stub& stub, const Request& request) {
  grpc::ClientContext context;
  Response response;
  return (stub.*rpc)(&context, request, &response);
}

v1::Tensor Int64s(std::vector<int64_t> values, std::vector<int64_t> shape) {
  v1::Tensor tensor;
  tensor.set_dtype(v1::DTYPE_INT64);
  for (int64_t v : values) tensor.add_int64_values(v);
  for (int64_t d : shape) tensor.add_shape(d);
  return tensor;
}

v1::Tensor Float32s(std::vector<float> values, std::vector<int64_t> shape) {
  v1::Tensor tensor;
  tensor.set_dtype(v1::DTYPE_FLOAT32);
  for (float v : values) tensor.add_float32_values(v);
  for (int64_t d : shape) tensor.add_shape(d);
  return tensor;
}

grpc::Status Make(Stub& stub, const std::function<void(v1::MakeRequest&)>& fill) {
  v1::MakeRequest request;
  request.set_env_id("Taxi-v3");
  fill(request);
  return Call(&Stub::Make, stub, request);
}

grpc::Status Step(Stub& stub, const std::string& handle, const v1::Tensor& action) {
  v1::StepRequest request;
  request.set_handle(handle);
  *request.mutable_action() = action;
  return Call(&Stub::Step, stub, request);
}

std::vector<Case> Cases() {
  constexpr auto kInvalid = grpc::StatusCode::INVALID_ARGUMENT;
  constexpr auto kNotFound = grpc::StatusCode::NOT_FOUND;
  constexpr auto kPrecondition = grpc::StatusCode::FAILED_PRECONDITION;
  constexpr auto kExhausted = grpc::StatusCode::RESOURCE_EXHAUSTED;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  return {
      // Make.
      {"Make: no id",
       [](Stub& s, const Handles&) { return Make(s, [](auto& r) { r.clear_env_id(); }); }, kInvalid,
       "env_id is empty"},
      {"Make: unknown id",
       [](Stub& s, const Handles&) { return Make(s, [](auto& r) { r.set_env_id("Taxi-v9"); }); },
       kNotFound, "Taxi-v9"},
      {"Make: unknown kwarg",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) {
           (*r.mutable_kwargs()->mutable_fields())["colour"].set_number_value(1);
         });
       },
       kInvalid, "colour"},
      {"Make: kwarg of the wrong type",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) {
           (*r.mutable_kwargs()->mutable_fields())["is_rainy"].set_string_value("yes");
         });
       },
       kInvalid, "is_rainy"},
      {"Make: render mode not declared",
       [](Stub& s, const Handles&) { return Make(s, [](auto& r) { r.set_render_mode("human"); }); },
       kInvalid, "human"},
      {"Make: negative time limit",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) { r.set_max_episode_steps(-5); });
       },
       kInvalid, "max_episode_steps"},
      {"Make: no copies",
       [](Stub& s, const Handles&) { return Make(s, [](auto& r) { r.set_num_envs(0); }); },
       kInvalid, "num_envs"},
      {"Make: negative copies",
       [](Stub& s, const Handles&) { return Make(s, [](auto& r) { r.set_num_envs(-3); }); },
       kInvalid, "num_envs"},
      {"Make: huge copies",
       [](Stub& s, const Handles&) { return Make(s, [](auto& r) { r.set_num_envs(1 << 30); }); },
       kExhausted, "--max_vector_copies"},
      {"Make: autoreset mode without copies",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) { r.set_autoreset_mode(v1::AUTORESET_MODE_SAME_STEP); });
       },
       kInvalid, "autoreset_mode"},
      // Reset.
      {"Reset: no handle",
       [](Stub& s, const Handles&) { return Call(&Stub::Reset, s, v1::ResetRequest()); }, kInvalid,
       "handle is empty"},
      {"Reset: unknown handle",
       [](Stub& s, const Handles&) {
         v1::ResetRequest r;
         r.set_handle("0123456789abcdef0123456789abcdef");
         return Call(&Stub::Reset, s, r);
       },
       kNotFound, "no environment has handle"},
      {"Reset: unknown option",
       [](Stub& s, const Handles& h) {
         v1::ResetRequest r;
         r.set_handle(h.taxi);
         (*r.mutable_options()->mutable_fields())["start_state"].set_number_value(3);
         return Call(&Stub::Reset, s, r);
       },
       kInvalid, "start_state"},
      {"Reset: a vector environment",
       [](Stub& s, const Handles& h) {
         v1::ResetRequest r;
         r.set_handle(h.vector_taxi);
         return Call(&Stub::Reset, s, r);
       },
       kPrecondition, "vector"},
      // Step.
      {"Step: no action",
       [](Stub& s, const Handles& h) {
         v1::StepRequest r;
         r.set_handle(h.taxi);
         return Call(&Stub::Step, s, r);
       },
       kInvalid, "action is missing"},
      {"Step: wrong dtype",
       [](Stub& s, const Handles& h) { return Step(s, h.taxi, Float32s({1}, {})); }, kInvalid,
       "action"},
      {"Step: wrong shape",
       [](Stub& s, const Handles& h) {
         return Step(s, h.taxi, Int64s({1, 2}, {2}));
       },
       kInvalid, "shape"},
      {"Step: outside the space",
       [](Stub& s, const Handles& h) { return Step(s, h.taxi, Int64s({6}, {})); }, kInvalid,
       "Discrete(6)"},
      {"Step: negative action",
       [](Stub& s, const Handles& h) { return Step(s, h.taxi, Int64s({-1}, {})); }, kInvalid,
       "Discrete(6)"},
      {"Step: values that do not fill the shape",
       [](Stub& s, const Handles& h) {
         return Step(s, h.taxi, Int64s({1, 2, 3}, {2}));
       },
       kInvalid, "action"},
      {"Step: NaN",
       [nan](Stub& s, const Handles& h) { return Step(s, h.pendulum, Float32s({nan}, {1})); },
       kInvalid, "NaN"},
      {"Step: infinity",
       [inf](Stub& s, const Handles& h) { return Step(s, h.pendulum, Float32s({inf}, {1})); },
       kInvalid, "inf"},
      {"Step: before reset",
       [](Stub& s, const Handles& h) { return Step(s, h.fresh_taxi, Int64s({1}, {})); },
       kPrecondition, "before Reset"},
      {"Step: a vector environment",
       [](Stub& s, const Handles& h) { return Step(s, h.vector_taxi, Int64s({1}, {})); },
       kPrecondition, "vector"},
      {"Step: over the message size",
       [](Stub& s, const Handles& h) {
         v1::Tensor huge;
         huge.set_dtype(v1::DTYPE_UINT8);
         huge.add_shape(5 << 20);
         huge.set_uint8_values(std::string(5 << 20, 'x'));
         return Step(s, h.taxi, huge);
       },
       kExhausted, ""},
      // Render, Close, GetTransitionModel.
      {"Render: no render mode",
       [](Stub& s, const Handles& h) {
         v1::RenderRequest r;
         r.set_handle(h.cart_pole);
         return Call(&Stub::Render, s, r);
       },
       kPrecondition, "render_mode"},
      {"Render: unknown handle",
       [](Stub& s, const Handles&) {
         v1::RenderRequest r;
         r.set_handle("nope");
         return Call(&Stub::Render, s, r);
       },
       kNotFound, "nope"},
      {"Close: no handle",
       [](Stub& s, const Handles&) { return Call(&Stub::Close, s, v1::CloseRequest()); }, kInvalid,
       "handle is empty"},
      {"Close: unknown handle",
       [](Stub& s, const Handles&) {
         v1::CloseRequest r;
         r.set_handle("nope");
         return Call(&Stub::Close, s, r);
       },
       kNotFound, "nope"},
      {"GetTransitionModel: none to give",
       [](Stub& s, const Handles& h) {
         v1::GetTransitionModelRequest r;
         r.set_handle(h.cart_pole);
         return Call(&Stub::GetTransitionModel, s, r);
       },
       kPrecondition, "no transition model"},
      // The vector calls.
      {"VectorReset: one environment",
       [](Stub& s, const Handles& h) {
         v1::VectorResetRequest r;
         r.set_handle(h.taxi);
         return Call(&Stub::VectorReset, s, r);
       },
       kPrecondition, "vector"},
      {"VectorReset: a mask of the wrong length",
       [](Stub& s, const Handles& h) {
         v1::VectorResetRequest r;
         r.set_handle(h.vector_taxi);
         r.add_reset_mask(true);
         return Call(&Stub::VectorReset, s, r);
       },
       kInvalid, "mask"},
      {"VectorStep: no actions",
       [](Stub& s, const Handles& h) {
         v1::VectorStepRequest r;
         r.set_handle(h.vector_taxi);
         return Call(&Stub::VectorStep, s, r);
       },
       kInvalid, "actions is missing"},
      {"VectorStep: actions of the wrong shape",
       [](Stub& s, const Handles& h) {
         v1::VectorStepRequest r;
         r.set_handle(h.vector_taxi);
         *r.mutable_actions() = Int64s({1, 2, 3}, {3});
         return Call(&Stub::VectorStep, s, r);
       },
       kInvalid, "shape"},
      {"VectorStep: one environment",
       [](Stub& s, const Handles& h) {
         v1::VectorStepRequest r;
         r.set_handle(h.taxi);
         *r.mutable_actions() = Int64s({1, 2}, {2});
         return Call(&Stub::VectorStep, s, r);
       },
       kPrecondition, "vector"},
  };
}

class ErrorMatrixTest : public ::testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server =
        testing::ServerProcess::Start();
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    channel_ = grpc::CreateChannel(server_->target(), grpc::InsecureChannelCredentials());
  }

  // A reset environment of `id`, or a fresh one; its handle is kept alive by `kept_`.
  std::string Made(const std::string& id, bool reset, MakeOptions options = {}) {
    absl::StatusOr<std::unique_ptr<RemoteEnv>> env = RemoteEnv::Make(channel_, id, {}, options);
    EXPECT_TRUE(env.ok()) << env.status();
    if (!env.ok()) return "";
    if (reset) {
      EXPECT_TRUE((*env)->Reset(0).ok());
    }
    kept_.push_back(*std::move(env));
    return kept_.back()->handle();
  }

  std::unique_ptr<testing::ServerProcess> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::vector<std::unique_ptr<RemoteEnv>> kept_;
};

TEST_F(ErrorMatrixTest, EveryBadRequestGetsItsCodeAndTouchesNoOtherClient) {
  // The bystander and its untouched twin, on a channel of their own.
  auto other = grpc::CreateChannel(server_->target(), grpc::InsecureChannelCredentials());
  std::unique_ptr<RemoteEnv> bystander = *RemoteEnv::Make(other, "Taxi-v3");
  std::unique_ptr<RemoteEnv> twin = *RemoteEnv::Make(other, "Taxi-v3");
  ASSERT_TRUE(bystander->Reset(21).ok());
  ASSERT_TRUE(twin->Reset(21).ok());
  auto stub = v1::EnvService::NewStub(channel_);
  const std::vector<Case> cases = Cases();
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    SCOPED_TRACE(c.name);
    kept_.clear();
    Handles handles;
    handles.taxi = Made("Taxi-v3", true, {.render_mode = "ansi"});
    handles.fresh_taxi = Made("Taxi-v3", false);
    handles.pendulum = Made("Pendulum-v1", true);
    handles.cart_pole = Made("CartPole-v1", true);
    {
      v1::MakeRequest make;
      make.set_env_id("Taxi-v3");
      make.set_num_envs(2);
      v1::MakeResponse made;
      grpc::ClientContext context;
      ASSERT_TRUE(stub->Make(&context, make, &made).ok());
      handles.vector_taxi = made.handle();
      v1::VectorResetRequest reset;
      reset.set_handle(made.handle());
      ASSERT_TRUE(Call(&Stub::VectorReset, *stub, reset).ok());
    }
    const grpc::Status status = c.call(*stub, handles);
    EXPECT_EQ(status.error_code(), c.code) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(c.words));
    // The bystander steps on as its twin does.
    const int64_t action = static_cast<int64_t>(i % 4);
    absl::StatusOr<StepResult> mine = bystander->Step(action);
    absl::StatusOr<StepResult> untouched = twin->Step(action);
    ASSERT_TRUE(mine.ok() && untouched.ok()) << mine.status();
    EXPECT_EQ(mine->observation, untouched->observation);
    v1::CloseRequest close;
    close.set_handle(handles.vector_taxi);
    EXPECT_TRUE(Call(&Stub::Close, *stub, close).ok());
  }
  EXPECT_EQ(server_->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::client
