// RemoteVectorEnv against the real server: a vector environment over the wire, unary or on a
// Session stream, gives what the same vector environment gives in-process, in every autoreset
// mode; infos travel packed only to the clients that ask; and the mistakes of mixing vector and
// single calls are refused with the right codes.
#include "client_cpp/remote_vector_env.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "client_cpp/remote_env.h"
#include "client_cpp/unary_call.h"
#include "common/rng.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "envs/vector_env.h"
#include "tests/integration/shared_server_test.h"
#include "wire/packed_infos.h"

namespace gymrpc::client {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

class RemoteVectorEnvTest : public testing::SharedServerTest {
 protected:
  static std::unique_ptr<RemoteVectorEnv> MakeVectorOrDie(const std::string& id, int n,
                                                          VectorMakeOptions options = {}) {
    absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> env =
        RemoteVectorEnv::Make(*channel_, id, n, {}, options);
    EXPECT_TRUE(env.ok()) << env.status();
    return env.ok() ? std::move(*env) : nullptr;
  }
};

// One random action per copy, stacked.
Tensor SampleActions(const Space& single, int n, Rng& rng) {
  std::vector<int64_t> actions;
  for (int i = 0; i < n; ++i) actions.push_back(single.Sample(rng).AsInt64(0));
  return Tensor::Vector(actions);
}

struct Case {
  const char* id;
  AutoresetMode mode;
  bool streaming;
};

class RemoteVectorEnvMatchTest : public RemoteVectorEnvTest,
                                 public ::testing::WithParamInterface<Case> {};

TEST_P(RemoteVectorEnvMatchTest, OverTheWireMatchesInProcess) {
  const Case c = GetParam();
  constexpr int kCopies = 4;
  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterToyTextEnvs(registry).ok());
  ASSERT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  // A short time limit, so that every copy ends episodes (Taxi's random walks rarely finish).
  absl::StatusOr<std::unique_ptr<envs::VectorEnv>> local =
      envs::MakeVectorEnv(registry, c.id, kCopies, {}, 30, c.mode);
  ASSERT_TRUE(local.ok()) << local.status();
  std::unique_ptr<RemoteVectorEnv> remote = MakeVectorOrDie(
      c.id, kCopies, {.max_episode_steps = 30, .autoreset_mode = c.mode, .streaming = c.streaming});
  ASSERT_NE(remote, nullptr);
  EXPECT_EQ(remote->num_envs(), kCopies);
  EXPECT_EQ(remote->observation_space(), (*local)->observation_space());
  EXPECT_EQ(remote->action_space(), (*local)->action_space());

  absl::StatusOr<VectorResetResult> a = remote->Reset(11);
  absl::StatusOr<VectorResetResult> b = (*local)->Reset(11, {});
  ASSERT_TRUE(a.ok() && b.ok()) << a.status() << b.status();
  EXPECT_EQ(a->observations, b->observations);
  EXPECT_EQ(a->infos, b->infos);
  Rng rng(3);
  int episode_ends = 0;
  for (int t = 0; t < 100; ++t) {
    const Tensor actions = SampleActions(remote->single_action_space(), kCopies, rng);
    absl::StatusOr<VectorStepResult> x = remote->Step(actions);
    absl::StatusOr<VectorStepResult> y = (*local)->Step(actions);
    ASSERT_TRUE(x.ok() && y.ok()) << x.status() << y.status();
    ASSERT_EQ(x->observations, y->observations) << t;
    EXPECT_EQ(x->rewards, y->rewards);
    EXPECT_EQ(x->terminated, y->terminated);
    EXPECT_EQ(x->truncated, y->truncated);
    EXPECT_EQ(x->infos, y->infos);
    std::vector<bool> ended(kCopies);
    for (int i = 0; i < kCopies; ++i) ended[i] = x->terminated[i] || x->truncated[i];
    episode_ends += static_cast<int>(std::count(ended.begin(), ended.end(), true));
    if (c.mode == AutoresetMode::kDisabled &&
        std::find(ended.begin(), ended.end(), true) != ended.end()) {
      // The client resets the copies that ended, and only those.
      ASSERT_TRUE(remote->Reset(std::nullopt, {}, ended).ok());
      ASSERT_TRUE((*local)->Reset(std::nullopt, {}, &ended).ok());
    }
  }
  EXPECT_GT(episode_ends, kCopies);  // The autoreset paths were taken.
}

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  static constexpr const char* kModes[] = {"NextStep", "SameStep", "Disabled"};
  std::string id = info.param.id;
  std::erase_if(id, [](char ch) { return !std::isalnum(static_cast<unsigned char>(ch)); });
  return id + kModes[static_cast<int>(info.param.mode)] +
         (info.param.streaming ? "Streaming" : "Unary");
}

INSTANTIATE_TEST_SUITE_P(Modes, RemoteVectorEnvMatchTest,
                         ::testing::Values(Case{"CartPole-v1", AutoresetMode::kNextStep, false},
                                           Case{"CartPole-v1", AutoresetMode::kSameStep, true},
                                           Case{"Taxi-v3", AutoresetMode::kNextStep, true},
                                           Case{"Taxi-v3", AutoresetMode::kSameStep, false},
                                           Case{"Taxi-v3", AutoresetMode::kDisabled, false}),
                         CaseName);

TEST_F(RemoteVectorEnvTest, CopyIIsTheSingleEnvironmentSeededWithSeedPlusI) {
  std::unique_ptr<RemoteVectorEnv> vector = MakeVectorOrDie("CartPole-v1", 3);
  std::unique_ptr<RemoteEnv> single = MakeOrDie("CartPole-v1");
  ASSERT_TRUE(vector && single);
  absl::StatusOr<VectorResetResult> reset = vector->Reset(100);
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(reset->observations.shape(), (std::vector<int64_t>{3, 4}));
  for (int i = 0; i < 3; ++i) {
    absl::StatusOr<ResetResult> one = single->Reset(100 + i);
    ASSERT_TRUE(one.ok());
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(reset->observations.AsDouble(4 * i + k), one->observation.AsDouble(k));
    }
  }
}

TEST_F(RemoteVectorEnvTest, InfosArePackedOnlyForTheClientsThatAsk) {
  constexpr int kCopies = 3;
  auto stub = v1::EnvService::NewStub(*channel_);
  const auto make = [&](bool pack_infos) {
    grpc::ClientContext context;
    v1::MakeRequest request;
    request.set_env_id("Taxi-v3");
    request.set_num_envs(kCopies);
    request.set_pack_infos(pack_infos);
    v1::MakeResponse response;
    EXPECT_TRUE(stub->Make(&context, request, &response).ok());
    return response.handle();
  };
  const auto reset = [&](const std::string& handle) {
    grpc::ClientContext context;
    v1::VectorResetRequest request;
    request.set_handle(handle);
    request.set_seed(5);
    v1::VectorResetResponse response;
    EXPECT_TRUE(stub->VectorReset(&context, request, &response).ok());
    return response;
  };
  // A client written before pack_infos gets every key of every copy in its Struct.
  const std::string old_handle = make(false);
  const v1::VectorResetResponse per_copy = reset(old_handle);
  EXPECT_EQ(per_copy.packed_infos_size(), 0);
  ASSERT_EQ(per_copy.infos_size(), kCopies);
  for (const google::protobuf::Struct& info : per_copy.infos()) {
    EXPECT_EQ(info.fields().count("prob"), 1);
    EXPECT_EQ(info.fields().count("action_mask"), 1);
  }
  // One that asks gets Taxi's two keys as a tensor each, and no Struct at all.
  const std::string packed_handle = make(true);
  const v1::VectorResetResponse packed = reset(packed_handle);
  EXPECT_EQ(packed.infos_size(), 0);
  ASSERT_EQ(packed.packed_infos_size(), 2);
  const v1::PackedInfo& mask = packed.packed_infos(0);
  EXPECT_EQ(mask.key(), "action_mask");
  EXPECT_EQ(mask.values().dtype(), v1::DTYPE_INT64);
  EXPECT_THAT(mask.values().shape(), ElementsAre(kCopies, 6));
  EXPECT_EQ(packed.packed_infos(1).key(), "prob");
  // The same infos either way.
  absl::StatusOr<std::vector<Struct>> from_per_copy =
      wire::UnpackInfos(per_copy.packed_infos(), per_copy.infos(), kCopies);
  absl::StatusOr<std::vector<Struct>> from_packed =
      wire::UnpackInfos(packed.packed_infos(), packed.infos(), kCopies);
  ASSERT_TRUE(from_per_copy.ok() && from_packed.ok())
      << from_per_copy.status() << from_packed.status();
  EXPECT_EQ(*from_packed, *from_per_copy);
  EXPECT_TRUE(CloseHandle(*stub, old_handle, std::chrono::seconds(10)).ok());
  EXPECT_TRUE(CloseHandle(*stub, packed_handle, std::chrono::seconds(10)).ok());
}

TEST_F(RemoteVectorEnvTest, MixingVectorAndSingleCallsIsRefused) {
  std::unique_ptr<RemoteVectorEnv> vector = MakeVectorOrDie("Taxi-v3", 2);
  std::unique_ptr<RemoteEnv> single = MakeOrDie("Taxi-v3");
  ASSERT_TRUE(vector && single);
  auto stub = v1::EnvService::NewStub(*channel_);
  grpc::ClientContext step_context;
  v1::StepRequest step;
  step.set_handle(vector->handle());
  step.mutable_action()->set_dtype(v1::DTYPE_INT64);
  step.mutable_action()->add_int64_values(0);
  v1::StepResponse step_response;
  grpc::Status status = stub->Step(&step_context, step, &step_response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("VectorStep"));

  grpc::ClientContext vector_context;
  v1::VectorResetRequest vector_reset;
  vector_reset.set_handle(single->handle());
  v1::VectorResetResponse vector_reset_response;
  status = stub->VectorReset(&vector_context, vector_reset, &vector_reset_response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("num_envs"));

  // A batch of the wrong shape changes nothing.
  ASSERT_TRUE(vector->Reset(0).ok());
  absl::Status wrong = vector->Step(Tensor::Vector(std::vector<int64_t>{0, 1, 2})).status();
  EXPECT_EQ(wrong.code(), absl::StatusCode::kInvalidArgument) << wrong;
  absl::Status outside = vector->Step(Tensor::Vector(std::vector<int64_t>{0, 6})).status();
  EXPECT_EQ(outside.code(), absl::StatusCode::kInvalidArgument) << outside;
  EXPECT_THAT(outside.message(), HasSubstr("actions[1]"));
}

TEST_F(RemoteVectorEnvTest, BadVectorMakesAreRefused) {
  auto make = [](int n, const std::string& render_mode, v1::AutoresetMode mode, bool vector,
                 bool pack_infos = false) {
    auto stub = v1::EnvService::NewStub(*channel_);
    grpc::ClientContext context;
    v1::MakeRequest request;
    request.set_env_id("CartPole-v1");
    if (vector) request.set_num_envs(n);
    request.set_render_mode(render_mode);
    request.set_autoreset_mode(mode);
    request.set_pack_infos(pack_infos);
    v1::MakeResponse response;
    return stub->Make(&context, request, &response);
  };
  EXPECT_EQ(make(0, "", v1::AUTORESET_MODE_UNSPECIFIED, true).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(make(2, "rgb_array", v1::AUTORESET_MODE_UNSPECIFIED, true).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(make(1, "", v1::AUTORESET_MODE_SAME_STEP, false).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(make(2, "", static_cast<v1::AutoresetMode>(9), true).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  const grpc::Status packed_single =
      make(1, "", v1::AUTORESET_MODE_UNSPECIFIED, false, /*pack_infos=*/true);
  EXPECT_EQ(packed_single.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(packed_single.error_message(), HasSubstr("pack_infos applies to vector"));
  // The shared server's limit is the default 1,024 copies per vector environment.
  grpc::Status over = make(5000, "", v1::AUTORESET_MODE_UNSPECIFIED, true);
  EXPECT_EQ(over.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(over.error_message(), HasSubstr("--max_vector_copies"));
}

}  // namespace
}  // namespace gymrpc::client
