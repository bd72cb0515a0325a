// The registry and the wrappers every made environment gets: kwargs validation, render modes,
// the time limit and OrderEnforcing (call order, reset options, actions).
#include "envs/registry.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "envs/order_enforcing.h"
#include "envs/time_limit.h"

namespace gymrpc::envs {
namespace {

using ::testing::HasSubstr;

// Counts up by the action from the reset option "start" (0 when not given); terminates when the
// count reaches `goal`.
class CounterEnv : public Env {
 public:
  explicit CounterEnv(int64_t goal) : goal_(goal) {}
  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t>, const Struct& options) override {
    auto start = options.find("start");
    count_ = start == options.end() ? 0 : static_cast<int64_t>(start->second.number_value());
    return ResetResult{Tensor::Scalar(count_), {}};
  }
  absl::StatusOr<StepResult> Step(const Tensor& action) override {
    count_ += action.AsInt64(0);
    return StepResult{Tensor::Scalar(count_), 1.0, count_ >= goal_, false, {}};
  }
  absl::StatusOr<RenderFrame> Render() override { return RenderFrame(std::to_string(count_)); }

 private:
  int64_t goal_;
  int64_t count_ = 0;
  Space observation_space_ = Space::Discrete(1000);
  Space action_space_ = Space::Discrete(3);
};

Registry MakeRegistry() {
  Registry registry;
  EnvSpec spec{.id = "Counter-v1",
               .description = "counts",
               .max_episode_steps = 5,
               .render_modes = {"ansi"},
               .kwargs = {{.name = "goal",
                           .type = KwargType::kInt,
                           .default_value = 100,
                           .description = "the count that ends the episode",
                           .min = 1}},
               .reset_options = {{.name = "start",
                                  .type = KwargType::kInt,
                                  .default_value = 0,
                                  .description = "the count to start from",
                                  .min = 0,
                                  .max = 10}}};
  EXPECT_TRUE(registry
                  .Register(spec,
                            [](const Kwargs& kwargs) -> absl::StatusOr<std::unique_ptr<Env>> {
                              return std::make_unique<CounterEnv>(kwargs.GetInt("goal"));
                            })
                  .ok());
  return registry;
}

TEST(RegistryTest, UnknownIdsAreNotFoundAndNameWhatExists) {
  const Registry registry = MakeRegistry();
  absl::StatusOr<const EnvSpec*> other_version = registry.Find("Counter-v0");
  EXPECT_EQ(other_version.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(other_version.status().message()),
              HasSubstr("versions of Counter here: Counter-v1"));
  absl::StatusOr<const EnvSpec*> unknown = registry.Find("Nothing-v0");
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(unknown.status().message()), HasSubstr("registered ids: Counter-v1"));
  EXPECT_EQ(registry.Make("Nope").status().code(), absl::StatusCode::kNotFound);
}

TEST(RegistryTest, RegistrationRefusesBadAndDuplicateIds) {
  Registry registry = MakeRegistry();
  auto factory = [](const Kwargs&) -> absl::StatusOr<std::unique_ptr<Env>> {
    return std::make_unique<CounterEnv>(1);
  };
  EXPECT_EQ(registry.Register({.id = "Counter-v1"}, factory).code(),
            absl::StatusCode::kAlreadyExists);
  EXPECT_EQ(registry.Register({.id = "NoVersion"}, factory).code(),
            absl::StatusCode::kInvalidArgument);
  // An environment is not told its render mode, so it may declare only one.
  const absl::Status two_modes =
      registry.Register({.id = "Two-v0", .render_modes = {"ansi", "rgb_array"}}, factory);
  EXPECT_EQ(two_modes.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(two_modes.message()), HasSubstr("declares render modes ansi, rgb_array"));
  EXPECT_EQ(registry.List().size(), 1u);
}

TEST(RegistryTest, AHugeIdOrRenderModeIsEchoedShortened) {
  const Registry registry = MakeRegistry();
  const std::string huge(10000, 'X');
  const absl::Status unknown = registry.Find(huge).status();
  EXPECT_EQ(unknown.code(), absl::StatusCode::kNotFound);
  EXPECT_LT(unknown.message().size(), 300u);
  EXPECT_THAT(std::string(unknown.message()), HasSubstr("... (10000 bytes)"));
  const absl::Status mode = registry.Make("Counter-v1", {}, huge).status();
  EXPECT_EQ(mode.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_LT(mode.message().size(), 300u);
}

TEST(RegistryTest, ListsAndStringsWithoutLimitsGetTheDefaults) {
  Registry registry;
  auto factory = [](const Kwargs&) -> absl::StatusOr<std::unique_ptr<Env>> {
    return std::make_unique<CounterEnv>(1);
  };
  ASSERT_TRUE(
      registry
          .Register({.id = "Lists-v0",
                     .kwargs = {{.name = "names", .type = KwargType::kStringList},
                                {.name = "weights", .type = KwargType::kDoubleList, .max_items = 4},
                                {.name = "mode", .type = KwargType::kString, .choices = {"a", "b"}},
                                {.name = "label", .type = KwargType::kString},
                                {.name = "size", .type = KwargType::kInt}},
                     .reset_options = {{.name = "tag", .type = KwargType::kString}}},
                    factory)
          .ok());
  const EnvSpec& spec = **registry.Find("Lists-v0");
  EXPECT_EQ(spec.kwargs[0].max_items, kDefaultMaxItems);
  EXPECT_EQ(spec.kwargs[0].max_string_bytes, kDefaultMaxStringBytes);
  EXPECT_EQ(spec.kwargs[1].max_items, 4);  // declared
  EXPECT_EQ(spec.kwargs[1].max_string_bytes, std::nullopt);
  EXPECT_EQ(spec.kwargs[2].max_string_bytes, std::nullopt);  // one of its choices
  EXPECT_EQ(spec.kwargs[3].max_string_bytes, kDefaultMaxStringBytes);
  EXPECT_EQ(spec.kwargs[4].max_items, std::nullopt);
  EXPECT_EQ(spec.reset_options[0].max_string_bytes, kDefaultMaxStringBytes);
  EXPECT_EQ(registry.Make("Lists-v0", {{"names", List(kDefaultMaxItems + 1, Value("n"))}})
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(RegistryTest, HeldBytesIsWhatTheSpecDeclaresForTheKwargs) {
  Registry registry = MakeRegistry();
  EXPECT_EQ(*registry.HeldBytes("Counter-v1"), kDefaultHeldBytes);
  auto factory = [](const Kwargs& kwargs) -> absl::StatusOr<std::unique_ptr<Env>> {
    return std::make_unique<CounterEnv>(kwargs.GetInt("goal"));
  };
  ASSERT_TRUE(
      registry
          .Register(
              {.id = "Costly-v0",
               .kwargs = {{.name = "goal", .type = KwargType::kInt, .default_value = 10, .min = 1}},
               .held_bytes =
                   [](const Struct& kwargs) {
                     return static_cast<int64_t>(kwargs.at("goal").number_value() * 1000);
                   }},
              factory)
          .ok());
  // The defaults fill in what is not given; bad kwargs get Make's errors.
  EXPECT_EQ(*registry.HeldBytes("Costly-v0"), 10000);
  EXPECT_EQ(*registry.HeldBytes("Costly-v0", {{"goal", 7}}), 7000);
  EXPECT_EQ(registry.HeldBytes("Costly-v0", {{"goal", 0}}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(registry.HeldBytes("Nope-v0").status().code(), absl::StatusCode::kNotFound);
}

TEST(RegistryTest, MakeValidatesKwargsRenderModeAndTimeLimit) {
  const Registry registry = MakeRegistry();
  EXPECT_EQ(registry.Make("Counter-v1", {{"goal", 0}}).status().code(),
            absl::StatusCode::kInvalidArgument);
  absl::StatusOr<std::unique_ptr<Env>> rgb = registry.Make("Counter-v1", {}, "rgb_array");
  EXPECT_EQ(rgb.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(rgb.status().message()), HasSubstr("declared render modes: ansi"));
  EXPECT_EQ(registry.Make("Counter-v1", {}, "", 0).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(RegistryTest, MadeEnvironmentsTruncateAtTheLimit) {
  const Registry registry = MakeRegistry();
  std::unique_ptr<Env> env = *registry.Make("Counter-v1");
  ASSERT_TRUE(env->Reset(0, {}).ok());
  for (int i = 1; i <= 5; ++i) {
    absl::StatusOr<StepResult> step = env->Step(Tensor::Scalar(int64_t{1}));
    ASSERT_TRUE(step.ok()) << step.status();
    EXPECT_FALSE(step->terminated);
    EXPECT_EQ(step->truncated, i == 5) << "step " << i;
  }
  absl::StatusOr<StepResult> after = env->Step(Tensor::Scalar(int64_t{1}));
  EXPECT_EQ(after.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(after.status().message()), HasSubstr("truncated after 5 steps"));
  ASSERT_TRUE(env->Reset(std::nullopt, {}).ok());
  EXPECT_TRUE(env->Step(Tensor::Scalar(int64_t{1})).ok());
}

TEST(RegistryTest, MaxEpisodeStepsOverridesTheSpec) {
  const Registry registry = MakeRegistry();
  std::unique_ptr<Env> env = *registry.Make("Counter-v1", {}, "", 2);
  ASSERT_TRUE(env->Reset(0, {}).ok());
  EXPECT_FALSE(env->Step(Tensor::Scalar(int64_t{0}))->truncated);
  EXPECT_TRUE(env->Step(Tensor::Scalar(int64_t{0}))->truncated);
}

TEST(OrderEnforcingTest, StepBeforeResetAndAfterTerminationAreRefused) {
  const Registry registry = MakeRegistry();
  std::unique_ptr<Env> env = *registry.Make("Counter-v1", {{"goal", 2}}, "ansi");
  absl::StatusOr<StepResult> early = env->Step(Tensor::Scalar(int64_t{1}));
  EXPECT_EQ(early.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(early.status().message()),
              HasSubstr("Counter-v1: Step called before Reset: call Reset"));
  absl::StatusOr<RenderFrame> frame = env->Render();
  EXPECT_EQ(frame.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(frame.status().message()),
              HasSubstr("Counter-v1: Render called before Reset"));
  ASSERT_TRUE(env->Reset(0, {}).ok());
  EXPECT_TRUE(env->Step(Tensor::Scalar(int64_t{2}))->terminated);
  absl::StatusOr<StepResult> after = env->Step(Tensor::Scalar(int64_t{1}));
  EXPECT_EQ(after.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(after.status().message()), HasSubstr("terminated after 1 steps"));
}

TEST(OrderEnforcingTest, ARefusedActionDoesNotAdvanceTheEnvironment) {
  const Registry registry = MakeRegistry();
  std::unique_ptr<Env> env = *registry.Make("Counter-v1", {}, "ansi");
  ASSERT_TRUE(env->Reset(0, {}).ok());
  ASSERT_TRUE(env->Step(Tensor::Scalar(int64_t{2})).ok());
  absl::StatusOr<StepResult> refused = env->Step(Tensor::Scalar(int64_t{3}));
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(refused.status().message()), HasSubstr("Counter-v1: action 3"));
  EXPECT_EQ(env->Step(Tensor::Scalar(1.0)).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(std::get<std::string>(*env->Render()), "2");
  // The refused steps did not count towards the time limit either.
  for (int i = 2; i <= 4; ++i) EXPECT_FALSE(env->Step(Tensor::Scalar(int64_t{0}))->truncated);
  EXPECT_TRUE(env->Step(Tensor::Scalar(int64_t{0}))->truncated);
}

TEST(OrderEnforcingTest, RenderWithoutARenderModeSaysWhichToChoose) {
  const Registry registry = MakeRegistry();
  std::unique_ptr<Env> env = *registry.Make("Counter-v1");
  ASSERT_TRUE(env->Reset(0, {}).ok());
  absl::StatusOr<RenderFrame> frame = env->Render();
  EXPECT_EQ(frame.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(frame.status().message()),
              HasSubstr("Counter-v1: the environment was made without a render_mode"));
  EXPECT_THAT(std::string(frame.status().message()), HasSubstr("render_mode one of: ansi"));
}

TEST(OrderEnforcingTest, ResetOptionsAreCheckedAgainstTheSpecAndPassedOnUnchanged) {
  const Registry registry = MakeRegistry();
  std::unique_ptr<Env> env = *registry.Make("Counter-v1", {}, "ansi");
  ASSERT_TRUE(env->Reset(0, {{"start", 7}}).ok());
  EXPECT_EQ(std::get<std::string>(*env->Render()), "7");
  const std::vector<std::pair<Struct, std::string>> refused = {
      {{{"begin", 1}}, "Counter-v1: unknown reset option 'begin'; accepted reset options: start"},
      {{{"start", 1.5}}, "Counter-v1: reset option 'start' must be an int, got 1.5 (number)"},
      {{{"start", "1"}}, "Counter-v1: reset option 'start' must be an int"},
      {{{"start", 11}}, "Counter-v1: reset option 'start' must be in [0, 10], got 11"},
      {{{"start", Value()}}, "Counter-v1: reset option 'start' must be an int, got null (null)"},
  };
  ASSERT_TRUE(env->Step(Tensor::Scalar(int64_t{1})).ok());
  for (const auto& [options, message] : refused) {
    absl::StatusOr<ResetResult> reset = env->Reset(0, options);
    EXPECT_EQ(reset.status().code(), absl::StatusCode::kInvalidArgument) << message;
    EXPECT_THAT(std::string(reset.status().message()), HasSubstr(message));
  }
  // The refused resets reached neither the environment nor the time limit: the episode of 8
  // goes on, and its fifth step is still the one that truncates.
  EXPECT_EQ(std::get<std::string>(*env->Render()), "8");
  for (int i = 2; i <= 4; ++i) EXPECT_FALSE(env->Step(Tensor::Scalar(int64_t{0}))->truncated);
  EXPECT_TRUE(env->Step(Tensor::Scalar(int64_t{0}))->truncated);
}

TEST(OrderEnforcingTest, AnIdWithoutResetOptionsSaysSo) {
  Registry registry;
  ASSERT_TRUE(registry
                  .Register({.id = "Plain-v0"},
                            [](const Kwargs&) -> absl::StatusOr<std::unique_ptr<Env>> {
                              return std::make_unique<CounterEnv>(5);
                            })
                  .ok());
  std::unique_ptr<Env> env = *registry.Make("Plain-v0");
  absl::StatusOr<ResetResult> reset = env->Reset(0, {{"start", 1}});
  EXPECT_EQ(reset.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(reset.status().message()),
              HasSubstr("Plain-v0: unknown reset option 'start'; Plain-v0 takes no reset options"));
  EXPECT_EQ(env->Step(Tensor::Scalar(int64_t{1})).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace gymrpc::envs
