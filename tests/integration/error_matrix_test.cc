// The error matrix: for every RPC, each way its request can be wrong, sent as a raw message the
// client library would never build (or as raw bytes that are no message at all), gets the code
// of the error table (docs/server.md, "Errors") and a message naming the problem, never
// INTERNAL or UNKNOWN, and never longer than kMaxMessageBytes however much the client sent.
// After every refused call a bystander client's episode goes on exactly as an untouched one
// does, so no mistake reaches another client's environment.
#include <gmock/gmock.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client_cpp/remote_env.h"
#include "gymrpc/v1/env_service.grpc.pb.h"
#include "tests/integration/server_process.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;
using Stub = v1::EnvService::Stub;

// The longest status message any case may get: a client's default limit on metadata is 8 KiB.
constexpr size_t kMaxMessageBytes = 1024;

// Handles the cases work on, made fresh for each case, and the channel for raw bytes.
struct Handles {
  std::string taxi;         // Taxi-v3, reset, rendering ansi
  std::string fresh_taxi;   // Taxi-v3, never reset
  std::string pendulum;     // Pendulum-v1, reset (Box actions)
  std::string cart_pole;    // CartPole-v1, reset, no transition model
  std::string vector_taxi;  // 2 copies of Taxi-v3, reset
  std::shared_ptr<grpc::Channel> channel;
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

// `bytes` sent as the request of `method` ("Make" of EnvService, or a full path), whatever they
// are.
grpc::Status RawCall(const Handles& h, const std::string& method, const std::string& bytes) {
  grpc::GenericStub stub(h.channel);
  grpc::ClientContext context;
  grpc::Slice slice(bytes);
  const grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer response;
  grpc::CompletionQueue queue;
  grpc::Status status;
  const std::string path =
      method.front() == '/' ? method : absl::StrCat("/gymrpc.v1.EnvService/", method);
  std::unique_ptr<grpc::GenericClientAsyncResponseReader> call =
      stub.PrepareUnaryCall(&context, path, request, &queue);
  call->StartCall();
  call->Finish(&response, &status, nullptr);
  void* tag = nullptr;
  bool ok = false;
  queue.Next(&tag, &ok);
  return status;
}

// A MakeRequest of Taxi-v3 whose kwargs nest `levels` structs, {"k": {"k": ... 1}}.
v1::MakeRequest NestedKwargs(int levels) {
  v1::MakeRequest request;
  request.set_env_id("Taxi-v3");
  google::protobuf::Struct* level = request.mutable_kwargs();
  for (int i = 1; i < levels; ++i) {
    level = (*level->mutable_fields())["k"].mutable_struct_value();
  }
  (*level->mutable_fields())["k"].set_number_value(1);
  return request;
}

// A 100x100 map with its start and goal in opposite corners.
google::protobuf::ListValue BigMap(int rows, int cols) {
  google::protobuf::ListValue map;
  for (int r = 0; r < rows; ++r) {
    std::string row(static_cast<size_t>(cols), '.');
    if (r == 0) row.front() = 'S';
    if (r == rows - 1) row.back() = 'G';
    map.add_values()->set_string_value(row);
  }
  return map;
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
      // What a client sends is echoed shortened, so the error itself reaches it.
      {"Make: a 10 KB id",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) { r.set_env_id(std::string(10000, 'X')); });
       },
       kNotFound, "... (10000 bytes)' is not registered"},
      {"Make: a 10 KB kwarg name",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) {
           (*r.mutable_kwargs()->mutable_fields())[std::string(10000, 'k')].set_number_value(1);
         });
       },
       kInvalid, "unknown kwarg"},
      {"Make: a 1 MB string value",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) {
           r.set_env_id("GridWorld-v0");
           (*r.mutable_kwargs()->mutable_fields())["preset"].set_string_value(
               std::string(1 << 20, 'p'));
         });
       },
       kInvalid, "'preset' must be one of"},
      {"Make: a 1 MB struct where a bool goes",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) {
           google::protobuf::Struct* value =
               (*r.mutable_kwargs()->mutable_fields())["is_rainy"].mutable_struct_value();
           for (int i = 0; i < 20000; ++i) {
             (*value->mutable_fields())[absl::StrCat("key", i)].set_string_value("value");
           }
         });
       },
       kInvalid, "'is_rainy' must be a bool"},
      {"Make: a huge render mode",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) { r.set_render_mode(std::string(10000, 'm')); });
       },
       kInvalid, "render_mode"},
      // Limits published in the spec (KwargSpec.max_items, max_string_bytes).
      {"Make: a map of 101 rows",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) {
           r.set_env_id("GridWorld-v0");
           *(*r.mutable_kwargs()->mutable_fields())["map"].mutable_list_value() = BigMap(101, 10);
         });
       },
       kInvalid, "'map' may have at most 100 values, got 101"},
      {"Make: a map of 101 columns",
       [](Stub& s, const Handles&) {
         return Make(s, [](auto& r) {
           r.set_env_id("GridWorld-v0");
           *(*r.mutable_kwargs()->mutable_fields())["map"].mutable_list_value() = BigMap(10, 101);
         });
       },
       kInvalid, "'map' may have strings of at most 100 bytes"},
      // Bytes that are no request: parsed by the server, INVALID_ARGUMENT, not INTERNAL.
      {"Make: kwargs nested 40 deep",
       [](Stub& s, const Handles&) { return Call(&Stub::Make, s, NestedKwargs(40)); }, kInvalid,
       "kwargs nests messages deeper than 100 levels"},
      {"Make: kwargs nested 33 deep (parsed, then refused as kwargs)",
       [](Stub& s, const Handles&) { return Call(&Stub::Make, s, NestedKwargs(33)); }, kInvalid,
       "unknown kwarg 'k'"},
      {"Make: an id that is not UTF-8",
       [](Stub&, const Handles& h) { return RawCall(h, "Make", "\x0a\x04Tax\xff"); }, kInvalid,
       "env_id holds a string that is not valid UTF-8"},
      {"Make: a kwarg name that is not UTF-8",
       [](Stub&, const Handles& h) {
         v1::MakeRequest request;
         request.set_env_id("Taxi-v3");
         (*request.mutable_kwargs()->mutable_fields())["KEY"].set_bool_value(true);
         std::string bytes = request.SerializeAsString();
         bytes.replace(bytes.find("KEY"), 3, "K\xe2\x28");
         return RawCall(h, "Make", bytes);
       },
       kInvalid, "kwargs holds a string that is not valid UTF-8"},
      {"Make: malformed bytes",
       [](Stub&, const Handles& h) { return RawCall(h, "Make", "\xff\xff\xff\xff"); }, kInvalid,
       "malformed bytes at offset 0"},
      {"Make: unknown lease",
       [](Stub& s, const Handles&) {
         return Make(s, [](v1::MakeRequest& r) { r.set_lease_id("no-such-lease"); });
       },
       kNotFound, "no open lease has id 'no-such-lease'"},
      {"Make: a 10 KB lease id",
       [](Stub& s, const Handles&) {
         return Make(s, [](v1::MakeRequest& r) { r.set_lease_id(std::string(10000, 'L')); });
       },
       kNotFound, "(10000 bytes)"},
      {"Lease: malformed bytes",
       [](Stub&, const Handles& h) { return RawCall(h, "Lease", "\xff\xff\xff\xff"); }, kInvalid,
       "malformed bytes at offset 0"},
      {"Health Check: malformed bytes",
       [](Stub&, const Handles& h) {
         return RawCall(h, "/grpc.health.v1.Health/Check", "\x0a\x09short");
       },
       kInvalid, "not a valid grpc.health.v1.HealthCheckRequest"},
      {"Health Check: a 10 KB service name",
       [](Stub&, const Handles& h) {
         // HealthCheckRequest.service (field 1) of 10,000 bytes: tag, varint length, bytes.
         return RawCall(h, "/grpc.health.v1.Health/Check",
                        absl::StrCat("\x0a\x90\x4e", std::string(10000, 'X')));
       },
       kNotFound, "(10000 bytes)"},
      {"Health Watch: malformed bytes",
       [](Stub&, const Handles& h) {
         return RawCall(h, "/grpc.health.v1.Health/Watch", "\xff\xff\xff");
       },
       kInvalid, "not a valid grpc.health.v1.HealthCheckRequest"},
      {"Health Watch: a service name that is not UTF-8",
       [](Stub&, const Handles& h) {
         return RawCall(h, "/grpc.health.v1.Health/Watch", "\x0a\x02\xc3\x28");
       },
       kInvalid, "service holds a string that is not valid UTF-8"},
      {"Step: a truncated request",
       [](Stub&, const Handles& h) {
         v1::StepRequest request;
         request.set_handle(h.taxi);
         *request.mutable_action() = Int64s({1}, {});
         const std::string bytes = request.SerializeAsString();
         return RawCall(h, "Step", bytes.substr(0, bytes.size() - 1));
       },
       kInvalid, "malformed bytes"},
      {"Reset: options nested 40 deep",
       [](Stub& s, const Handles& h) {
         v1::ResetRequest r;
         r.set_handle(h.taxi);
         *r.mutable_options() = NestedKwargs(40).kwargs();
         return Call(&Stub::Reset, s, r);
       },
       kInvalid, "options nests messages deeper"},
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
      {"Step: just outside the Box, shown exactly",
       [](Stub& s, const Handles& h) {
         v1::Tensor action;
         action.set_dtype(v1::DTYPE_FLOAT64);
         action.add_shape(1);
         action.add_float64_values(2.000000001);
         return Step(s, h.pendulum, action);
       },
       kInvalid, "action[0] = 2.000000001 is outside"},
      {"Step: a 1 MB handle",
       [](Stub& s, const Handles&) { return Step(s, std::string(1 << 20, 'h'), Int64s({1}, {})); },
       kNotFound, "(1048576 bytes)"},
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
       kExhausted, "(--max_message_bytes)"},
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
      {"VectorReset: a seed that wraps for copy 1",
       [](Stub& s, const Handles& h) {
         v1::VectorResetRequest r;
         r.set_handle(h.vector_taxi);
         r.set_seed(std::numeric_limits<uint64_t>::max());
         return Call(&Stub::VectorReset, s, r);
       },
       kInvalid, "at most 2^64 - 2"},
      {"VectorReset: a seed per copy, but one too few",
       [](Stub& s, const Handles& h) {
         v1::VectorResetRequest r;
         r.set_handle(h.vector_taxi);
         r.add_seeds(7);
         return Call(&Stub::VectorReset, s, r);
       },
       kInvalid, "1 seeds for 2 copies"},
      {"VectorReset: both seed and seeds",
       [](Stub& s, const Handles& h) {
         v1::VectorResetRequest r;
         r.set_handle(h.vector_taxi);
         r.set_seed(1);
         r.add_seeds(7);
         r.add_seeds(8);
         return Call(&Stub::VectorReset, s, r);
       },
       kInvalid, "not both"},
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
    handles.channel = channel_;
    const grpc::Status status = c.call(*stub, handles);
    EXPECT_EQ(status.error_code(), c.code) << status.error_message().substr(0, 2000);
    EXPECT_THAT(status.error_message(), HasSubstr(c.words));
    EXPECT_LE(status.error_message().size(), kMaxMessageBytes);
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
