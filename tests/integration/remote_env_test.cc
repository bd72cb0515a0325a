// RemoteEnv against the real server: the Gym API over the wire gives what the environment gives
// in-process, for every registered discrete environment.
#include "client_cpp/remote_env.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "tests/integration/shared_server_test.h"

namespace gymrpc::client {
namespace {

using ::testing::HasSubstr;

class RemoteEnvTest : public testing::SharedServerTest {};

TEST_F(RemoteEnvTest, ListEnvsDescribesEveryEnvironment) {
  absl::StatusOr<std::vector<v1::EnvSpec>> specs = ListEnvs(*channel_);
  ASSERT_TRUE(specs.ok()) << specs.status();
  std::vector<std::string> ids;
  for (const v1::EnvSpec& spec : *specs) ids.push_back(spec.id());
  EXPECT_THAT(ids, ::testing::IsSupersetOf({"GridWorld-v0", "Taxi-v3"}));
  for (const v1::EnvSpec& spec : *specs) {
    if (spec.id() != "Taxi-v3") continue;
    EXPECT_EQ(spec.observation_space().discrete().n(), 500);
    EXPECT_EQ(spec.action_space().discrete().n(), 6);
    EXPECT_EQ(spec.max_episode_steps(), 200);
    EXPECT_EQ(spec.reward_threshold(), 8.0);
    EXPECT_THAT(spec.render_modes(), ::testing::ElementsAre("ansi", "rgb_array"));
    EXPECT_EQ(spec.render_fps(), 4.0);  // Gymnasium's metadata["render_fps"]
    EXPECT_TRUE(spec.has_transition_model());
    EXPECT_FALSE(spec.description().empty());
    EXPECT_EQ(spec.reset_options_size(), 0);
  }
}

TEST_F(RemoteEnvTest, ListEnvsPublishesEachEnvironmentsResetOptions) {
  absl::StatusOr<std::vector<v1::EnvSpec>> specs = ListEnvs(*channel_);
  ASSERT_TRUE(specs.ok()) << specs.status();
  bool found = false;
  for (const v1::EnvSpec& spec : *specs) {
    if (spec.id() != "CartPole-v1") continue;
    found = true;
    ASSERT_EQ(spec.reset_options_size(), 2);
    EXPECT_EQ(spec.reset_options(0).name(), "low");
    EXPECT_EQ(spec.reset_options(0).type(), v1::KWARG_TYPE_DOUBLE);
    EXPECT_EQ(spec.reset_options(0).default_value().number_value(), -0.05);
    EXPECT_EQ(spec.reset_options(1).name(), "high");
    EXPECT_EQ(spec.reset_options(1).default_value().number_value(), 0.05);
    EXPECT_FALSE(spec.reset_options(1).description().empty());
  }
  EXPECT_TRUE(found);
}

TEST_F(RemoteEnvTest, TaxiOverTheWireMatchesTaxiInProcess) {
  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterToyTextEnvs(registry).ok());
  std::unique_ptr<envs::Env> local = *registry.Make("Taxi-v3", {}, "ansi");
  std::unique_ptr<RemoteEnv> remote = MakeOrDie("Taxi-v3", {}, {.render_mode = "ansi"});
  ASSERT_NE(remote, nullptr);
  EXPECT_EQ(remote->observation_space(), local->observation_space());
  EXPECT_EQ(remote->action_space(), local->action_space());

  for (uint64_t seed : {0, 1, 42}) {
    absl::StatusOr<ResetResult> remote_reset = remote->Reset(seed);
    absl::StatusOr<ResetResult> local_reset = local->Reset(seed, {});
    ASSERT_TRUE(remote_reset.ok()) << remote_reset.status();
    EXPECT_EQ(remote_reset->observation, local_reset->observation);
    EXPECT_EQ(remote_reset->info, local_reset->info);
    Rng actions(seed);
    for (int t = 0; t < 300; ++t) {
      const Tensor action = remote->action_space().Sample(actions);
      absl::StatusOr<StepResult> r = remote->Step(action);
      absl::StatusOr<StepResult> l = local->Step(action);
      ASSERT_TRUE(r.ok()) << r.status();
      ASSERT_TRUE(l.ok()) << l.status();
      EXPECT_EQ(r->observation, l->observation);
      EXPECT_EQ(r->reward, l->reward);
      EXPECT_EQ(r->terminated, l->terminated);
      EXPECT_EQ(r->truncated, l->truncated);
      EXPECT_EQ(r->info, l->info);
      EXPECT_EQ(std::get<std::string>(*remote->Render()), std::get<std::string>(*local->Render()));
      if (r->terminated || r->truncated) break;
    }
  }
  EXPECT_TRUE(remote->Close().ok());
}

TEST_F(RemoteEnvTest, PhysicsOverTheWireMatchesPhysicsInProcess) {
  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterPhysicsEnvs(registry).ok());
  for (const char* id : {"CartPole-v1", "Pendulum-v1", "PendulumCart-v0", "Elevator-v0"}) {
    std::unique_ptr<envs::Env> local = *registry.Make(id, {}, "rgb_array");
    std::unique_ptr<RemoteEnv> remote = MakeOrDie(id, {}, {.render_mode = "rgb_array"});
    ASSERT_NE(remote, nullptr);
    ASSERT_EQ(remote->Reset(5)->observation, local->Reset(5, {})->observation) << id;
    Rng actions(5);
    for (int t = 0; t < 40; ++t) {
      const Tensor action = remote->action_space().Sample(actions);
      absl::StatusOr<StepResult> r = remote->Step(action);
      absl::StatusOr<StepResult> l = local->Step(action);
      ASSERT_TRUE(r.ok() && l.ok()) << id << ": " << r.status() << " " << l.status();
      ASSERT_EQ(r->observation, l->observation) << id << " step " << t;
      ASSERT_EQ(r->reward, l->reward);
      ASSERT_EQ(r->info, l->info);
      if (r->terminated || r->truncated) break;
    }
    // The frame travels as raw (H, W, 3) bytes, identical to the local one.
    absl::StatusOr<RenderFrame> frame = remote->Render();
    ASSERT_TRUE(frame.ok()) << frame.status();
    const Tensor& image = std::get<Tensor>(*frame);
    EXPECT_EQ(image.dtype(), DType::kUint8);
    EXPECT_EQ(image.shape().size(), 3u);
    EXPECT_EQ(image, std::get<Tensor>(*local->Render())) << id;
  }
}

TEST_F(RemoteEnvTest, TheTransitionModelTravelsWhole) {
  envs::Registry registry;
  ASSERT_TRUE(envs::RegisterToyTextEnvs(registry).ok());
  for (const char* id : {"Taxi-v3", "GridWorld-v0"}) {
    std::unique_ptr<envs::Env> local = *registry.Make(id);
    std::unique_ptr<RemoteEnv> remote = MakeOrDie(id);
    ASSERT_NE(remote, nullptr);
    absl::StatusOr<TransitionModel> model = remote->GetTransitionModel();
    ASSERT_TRUE(model.ok()) << model.status();
    const TransitionModel& expected = *local->transition_model();
    ASSERT_EQ(model->num_states(), expected.num_states());
    ASSERT_EQ(model->num_actions(), expected.num_actions());
    for (int64_t s = 0; s < expected.num_states(); ++s) {
      for (int64_t a = 0; a < expected.num_actions(); ++a) {
        EXPECT_EQ(model->outcomes(s, a), expected.outcomes(s, a)) << id << " s=" << s << " a=" << a;
      }
    }
  }
}

TEST_F(RemoteEnvTest, TheSameSeedGivesTheSameEpisodeOnTwoEnvironments) {
  std::unique_ptr<RemoteEnv> a = MakeOrDie("GridWorld-v0", {{"slip", List{0.8, 0.1, 0.1, 0.0}}});
  std::unique_ptr<RemoteEnv> b = MakeOrDie("GridWorld-v0", {{"slip", List{0.8, 0.1, 0.1, 0.0}}});
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(a->Reset(7)->observation, b->Reset(7)->observation);
  for (int t = 0; t < 50; ++t) {
    const Tensor action = Tensor::Scalar(int64_t{t % 4});
    absl::StatusOr<StepResult> x = a->Step(action);
    absl::StatusOr<StepResult> y = b->Step(action);
    ASSERT_TRUE(x.ok() && y.ok());
    ASSERT_EQ(x->observation, y->observation) << "step " << t;
    if (x->terminated || x->truncated) break;
  }
}

TEST_F(RemoteEnvTest, KwargsAndTheTimeLimitOverrideReachTheEnvironment) {
  std::unique_ptr<RemoteEnv> env =
      MakeOrDie("GridWorld-v0", {{"preset", "4x4"}}, {.max_episode_steps = 3});
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->observation_space(), Space::Discrete(16));
  EXPECT_EQ(env->spec().max_episode_steps(), 3);
  ASSERT_TRUE(env->Reset(0).ok());
  // Walking into the top-left corner's wall keeps the agent in place: -1 per step, truncated
  // at the third.
  for (int t = 1; t <= 3; ++t) {
    absl::StatusOr<StepResult> step = env->Step(int64_t{0});
    ASSERT_TRUE(step.ok()) << step.status();
    EXPECT_EQ(step->reward, -1.0);
    EXPECT_EQ(step->truncated, t == 3);
  }
}

TEST_F(RemoteEnvTest, ClosingTwiceIsFineAndLaterCallsSayClosed) {
  std::unique_ptr<RemoteEnv> env = MakeOrDie("Taxi-v3");
  ASSERT_NE(env, nullptr);
  EXPECT_TRUE(env->Close().ok());
  EXPECT_TRUE(env->Close().ok());
  absl::StatusOr<ResetResult> reset = env->Reset(0);
  EXPECT_EQ(reset.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(reset.status().message()), HasSubstr("closed"));
}

}  // namespace
}  // namespace gymrpc::client
