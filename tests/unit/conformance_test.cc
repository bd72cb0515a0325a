// The conformance suite, after gymnasium/utils/env_checker.py: every registered environment,
// made through the registry as a user makes it, must pass each of these.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"

namespace gymrpc::envs {
namespace {

using ::testing::HasSubstr;

const Registry& AllEnvs() {
  static const Registry* registry = [] {
    auto* r = new Registry;
    EXPECT_TRUE(RegisterToyTextEnvs(*r).ok());
    EXPECT_TRUE(RegisterPhysicsEnvs(*r).ok());
    return r;
  }();
  return *registry;
}

std::vector<std::string> AllIds() {
  std::vector<std::string> ids;
  for (const EnvSpec* spec : AllEnvs().List()) ids.push_back(spec->id);
  return ids;
}

// The ids whose environments publish a transition model (for their default kwargs).
std::vector<std::string> IdsWithModels() {
  std::vector<std::string> ids;
  for (const std::string& id : AllIds()) {
    if ((*AllEnvs().Make(id))->transition_model() != nullptr) ids.push_back(id);
  }
  return ids;
}

class ConformanceTest : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Env> Make(std::optional<int> max_episode_steps = std::nullopt) {
    const EnvSpec* spec = *AllEnvs().Find(GetParam());
    const std::string mode = spec->render_modes.empty() ? "" : spec->render_modes.front();
    absl::StatusOr<std::unique_ptr<Env>> env =
        AllEnvs().Make(GetParam(), {}, mode, max_episode_steps);
    EXPECT_TRUE(env.ok()) << env.status();
    return std::move(*env);
  }
};

class TransitionModelConformanceTest : public ConformanceTest {};

// Everything observable about one step, to compare runs.
struct Record {
  Tensor observation;
  double reward;
  bool terminated;
  bool truncated;
  Struct info;
  bool operator==(const Record&) const = default;
};

std::vector<Record> Rollout(Env& env, uint64_t seed, int steps) {
  std::vector<Record> records;
  ResetResult reset = *env.Reset(seed, {});
  records.push_back({reset.observation, 0.0, false, false, reset.info});
  Rng actions(seed + 1000);
  for (int t = 0; t < steps; ++t) {
    StepResult step = *env.Step(env.action_space().Sample(actions));
    records.push_back({step.observation, step.reward, step.terminated, step.truncated, step.info});
    if (step.terminated || step.truncated) {
      reset = *env.Reset(std::nullopt, {});
      records.push_back({reset.observation, 0.0, false, false, reset.info});
    }
  }
  return records;
}

TEST_P(ConformanceTest, TheSameSeedGivesTheSameTrajectoryBitForBit) {
  std::unique_ptr<Env> a = Make();
  std::unique_ptr<Env> b = Make();
  EXPECT_EQ(Rollout(*a, 123, 500), Rollout(*b, 123, 500));
  // Reseeding the same environment replays it too.
  EXPECT_EQ(Rollout(*a, 9, 300), Rollout(*a, 9, 300));
}

TEST_P(ConformanceTest, ObservationsStayInsideTheObservationSpace) {
  std::unique_ptr<Env> env = Make();
  for (const Record& r : Rollout(*env, 5, 2000)) {
    ASSERT_TRUE(env->observation_space().Contains(r.observation))
        << r.observation.DebugString() << " not in " << env->observation_space().ToString();
    ASSERT_TRUE(std::isfinite(r.reward));
  }
}

TEST_P(ConformanceTest, StepBeforeResetIsRefused) {
  std::unique_ptr<Env> env = Make();
  Rng rng(0);
  EXPECT_EQ(env->Step(env->action_space().Sample(rng)).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

TEST_P(ConformanceTest, EpisodesAreTruncatedAtTheTimeLimit) {
  constexpr int kLimit = 7;
  std::unique_ptr<Env> env = Make(kLimit);
  Rng rng(1);
  for (int episode = 0; episode < 20; ++episode) {
    ASSERT_TRUE(env->Reset(episode, {}).ok());
    for (int t = 1; t <= kLimit; ++t) {
      StepResult step = *env->Step(env->action_space().Sample(rng));
      if (step.terminated) break;
      ASSERT_EQ(step.truncated, t == kLimit) << "step " << t;
    }
  }
}

// Gymnasium's passive checker wants metadata["render_fps"] from an environment that renders.
TEST_P(ConformanceTest, AnEnvironmentThatRendersDeclaresItsFramesPerSecond) {
  const EnvSpec* spec = *AllEnvs().Find(GetParam());
  if (spec->render_modes.empty()) {
    EXPECT_FALSE(spec->render_fps.has_value());
    return;
  }
  ASSERT_TRUE(spec->render_fps.has_value());
  EXPECT_GT(*spec->render_fps, 0.0);
}

TEST_P(ConformanceTest, EveryDeclaredRenderModeDraws) {
  const EnvSpec* spec = *AllEnvs().Find(GetParam());
  for (const std::string& mode : spec->render_modes) {
    std::unique_ptr<Env> env = *AllEnvs().Make(GetParam(), {}, mode);
    ASSERT_TRUE(env->Reset(0, {}).ok());
    absl::StatusOr<RenderFrame> frame = env->Render();
    ASSERT_TRUE(frame.ok()) << frame.status();
    if (mode == "ansi") {
      EXPECT_FALSE(std::get<std::string>(*frame).empty());
    } else if (mode == "rgb_array") {
      EXPECT_EQ(std::get<Tensor>(*frame).shape().size(), 3u);
    }
  }
}

TEST_P(ConformanceTest, RenderNeedsADeclaredModeAndAReset) {
  const EnvSpec* spec = *AllEnvs().Find(GetParam());
  const absl::Status undeclared = AllEnvs().Make(GetParam(), {}, "human").status();
  EXPECT_EQ(undeclared.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(undeclared.message(),
              HasSubstr(absl::StrCat(GetParam(), ": render_mode 'human' is not declared")));
  std::unique_ptr<Env> unrendered = *AllEnvs().Make(GetParam());
  ASSERT_TRUE(unrendered->Reset(0, {}).ok());
  const absl::Status refused = unrendered->Render().status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(
      refused.message(),
      HasSubstr(absl::StrCat(GetParam(), ": the environment was made without a render_mode")));
  for (const std::string& mode : spec->render_modes) {
    EXPECT_THAT(refused.message(), HasSubstr(mode));
    const absl::Status early = (*AllEnvs().Make(GetParam(), {}, mode))->Render().status();
    EXPECT_EQ(early.code(), absl::StatusCode::kFailedPrecondition);
    EXPECT_THAT(early.message(),
                HasSubstr(absl::StrCat(GetParam(), ": Render called before Reset")));
  }
}

TEST_P(ConformanceTest, UndeclaredResetOptionsAreRefusedNamingTheAcceptedOnes) {
  const EnvSpec* spec = *AllEnvs().Find(GetParam());
  std::vector<std::string> accepted;
  for (const KwargSpec& option : spec->reset_options) accepted.push_back(option.name);
  std::unique_ptr<Env> env = Make();
  const absl::Status refused = env->Reset(0, {{"no_such_option", 1}}).status();
  EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(
      refused.message(),
      HasSubstr(absl::StrCat(GetParam(), ": unknown reset option 'no_such_option'; ",
                             accepted.empty() ? absl::StrCat(GetParam(), " takes no reset options")
                                              : absl::StrCat("accepted reset options: ",
                                                             absl::StrJoin(accepted, ", ")))));
  // The refused Reset started no episode.
  Rng rng(0);
  EXPECT_EQ(env->Step(env->action_space().Sample(rng)).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

TEST_P(ConformanceTest, DeclaredResetOptionsOfTheWrongTypeAreRefused) {
  for (const KwargSpec& option : (*AllEnvs().Find(GetParam()))->reset_options) {
    std::unique_ptr<Env> env = Make();
    const absl::Status refused = env->Reset(0, {{option.name, Value(Struct{})}}).status();
    EXPECT_EQ(refused.code(), absl::StatusCode::kInvalidArgument) << option.name;
    const char* article = option.type == KwargType::kInt ? "' must be an " : "' must be a ";
    EXPECT_THAT(refused.message(),
                HasSubstr(absl::StrCat(GetParam(), ": reset option '", option.name, article)));
  }
}

// The declared defaults are what the environment does without the options.
TEST_P(ConformanceTest, DeclaredResetOptionDefaultsGiveTheUnoptionedEpisode) {
  Struct defaults;
  for (const KwargSpec& option : (*AllEnvs().Find(GetParam()))->reset_options) {
    if (!option.default_value.is_null()) defaults[option.name] = option.default_value;
  }
  std::unique_ptr<Env> with = Make();
  std::unique_ptr<Env> without = Make();
  ResetResult a = *with->Reset(17, defaults);
  ResetResult b = *without->Reset(17, {});
  EXPECT_EQ(a.observation, b.observation);
  EXPECT_EQ(a.info, b.info);
  Rng actions(17);
  for (int t = 0; t < 50; ++t) {
    const Tensor action = with->action_space().Sample(actions);
    absl::StatusOr<StepResult> sa = with->Step(action);
    absl::StatusOr<StepResult> sb = without->Step(action);
    ASSERT_TRUE(sa.ok() && sb.ok());
    ASSERT_EQ(sa->observation, sb->observation) << "step " << t;
    if (sa->terminated || sa->truncated) break;
  }
}

// "CartPole-v1" -> "CartPole_v1": test names allow no dashes.
std::string TestName(const ::testing::TestParamInfo<std::string>& param_info) {
  std::string name = param_info.param;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

TEST_P(TransitionModelConformanceTest, StepsFollowThePublishedModel) {
  std::unique_ptr<Env> env = Make();
  const TransitionModel* model = env->transition_model();
  ASSERT_NE(model, nullptr);
  ASSERT_EQ(model->num_states(), env->observation_space().n());
  ASSERT_EQ(model->num_actions(), env->action_space().n());
  for (int64_t s = 0; s < model->num_states(); ++s) {
    for (int64_t a = 0; a < model->num_actions(); ++a) {
      double total = 0.0;
      for (const Transition& t : model->outcomes(s, a)) total += t.probability;
      ASSERT_NEAR(total, 1.0, 1e-9) << "s=" << s << " a=" << a;
    }
  }
  Rng rng(2);
  int64_t state = env->Reset(3, {})->observation.AsInt64(0) - env->observation_space().start();
  for (int t = 0; t < 3000; ++t) {
    const Tensor action = env->action_space().Sample(rng);
    StepResult step = *env->Step(action);
    const int64_t next = step.observation.AsInt64(0) - env->observation_space().start();
    const auto& outcomes = model->outcomes(state, action.AsInt64(0) - env->action_space().start());
    EXPECT_TRUE(std::any_of(outcomes.begin(), outcomes.end(),
                            [&](const Transition& o) {
                              return o.next_state == next && o.reward == step.reward &&
                                     o.terminated == step.terminated;
                            }))
        << "s=" << state << " a=" << action.AsInt64(0) << " -> " << next;
    state = next;
    if (step.terminated || step.truncated) {
      state =
          env->Reset(std::nullopt, {})->observation.AsInt64(0) - env->observation_space().start();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, ConformanceTest, ::testing::ValuesIn(AllIds()), TestName);
INSTANTIATE_TEST_SUITE_P(WithModels, TransitionModelConformanceTest,
                         ::testing::ValuesIn(IdsWithModels()), TestName);

}  // namespace
}  // namespace gymrpc::envs
