#include "envs/toy_text/grid_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "common/gym_types.h"
#include "common/rng.h"
#include "common/status_macros.h"
#include "common/tensor.h"
#include "common/value.h"
#include "envs/kwargs.h"
#include "envs/registry.h"
#include "envs/render/ansi.h"

namespace gymrpc::envs {
namespace {

constexpr int64_t kLeft = 0;
constexpr int64_t kDown = 1;
constexpr int64_t kRight = 2;
constexpr int64_t kUp = 3;

absl::StatusOr<std::unique_ptr<Env>> Make(const Struct& given) {
  ASSIGN_OR_RETURN(Kwargs kwargs, Kwargs::Parse("GridWorld-v0", GridWorldSpec().kwargs, given));
  return MakeGridWorld(kwargs);
}

// GridWorld-v0 as a user makes it, through the registry and its wrappers.
std::unique_ptr<Env> MakeRegistered() {
  Registry registry;
  EXPECT_TRUE(registry.Register(GridWorldSpec(), MakeGridWorld).ok());
  absl::StatusOr<std::unique_ptr<Env>> env = registry.Make("GridWorld-v0", {}, "ansi");
  EXPECT_TRUE(env.ok()) << env.status();
  return env.ok() ? std::move(*env) : nullptr;
}

std::unique_ptr<Env> MakeOk(const Struct& given) {
  absl::StatusOr<std::unique_ptr<Env>> env = Make(given);
  EXPECT_TRUE(env.ok()) << env.status();
  return env.ok() ? std::move(*env) : nullptr;
}

List Strings(const std::vector<std::string>& rows) { return List(rows.begin(), rows.end()); }

int64_t ObsOf(const Tensor& observation) { return observation.AsInt64(0); }

StepResult StepOk(Env& env, int64_t action) {
  absl::StatusOr<StepResult> result = env.Step(Tensor::Scalar(action));
  EXPECT_TRUE(result.ok()) << result.status();
  return result.ok() ? *result : StepResult{};
}

std::string RenderOk(Env& env) {
  absl::StatusOr<RenderFrame> frame = env.Render();
  EXPECT_TRUE(frame.ok()) << frame.status();
  return frame.ok() ? std::get<std::string>(*frame) : "";
}

std::string Agent(char cell) {
  return Colorize(std::string(1, cell), AnsiColor::kRed, /*bold=*/false, /*highlight=*/true);
}

// Optimal state values by value iteration; terminated outcomes do not bootstrap.
std::vector<double> ValueIteration(const TransitionModel& model, double gamma) {
  std::vector<double> v(static_cast<size_t>(model.num_states()), 0.0);
  for (int iteration = 0; iteration < 10000; ++iteration) {
    double change = 0.0;
    std::vector<double> next(v.size());
    for (int64_t s = 0; s < model.num_states(); ++s) {
      double best = -std::numeric_limits<double>::infinity();
      for (int64_t a = 0; a < model.num_actions(); ++a) {
        double q = 0.0;
        for (const Transition& t : model.outcomes(s, a)) {
          q += t.probability * (t.reward + (t.terminated ? 0.0 : gamma * v[t.next_state]));
        }
        best = std::max(best, q);
      }
      next[s] = best;
      change = std::max(change, std::abs(best - v[s]));
    }
    v = std::move(next);
    if (change < 1e-12) break;
  }
  return v;
}

double Round2(double x) { return std::round(x * 100.0) / 100.0; }

// Every (s, a) of the model is a distribution over distinct next states.
void ExpectWellFormed(const TransitionModel& model) {
  for (int64_t s = 0; s < model.num_states(); ++s) {
    for (int64_t a = 0; a < model.num_actions(); ++a) {
      double total = 0.0;
      std::vector<int64_t> seen;
      for (const Transition& t : model.outcomes(s, a)) {
        EXPECT_GT(t.probability, 0.0);
        EXPECT_EQ(std::count(seen.begin(), seen.end(), t.next_state), 0) << s << " " << a;
        seen.push_back(t.next_state);
        total += t.probability;
      }
      EXPECT_NEAR(total, 1.0, 1e-12) << "state " << s << " action " << a;
    }
  }
}

TEST(GridWorldTest, SpecDeclaresLimitModesAndKwargs) {
  const EnvSpec spec = GridWorldSpec();
  EXPECT_EQ(spec.id, "GridWorld-v0");
  EXPECT_EQ(spec.max_episode_steps, 100);
  EXPECT_FALSE(spec.reward_threshold.has_value());
  EXPECT_EQ(spec.render_modes, std::vector<std::string>{"ansi"});
  std::vector<std::string> names;
  for (const KwargSpec& kwarg : spec.kwargs) names.push_back(kwarg.name);
  EXPECT_EQ(names, (std::vector<std::string>{"preset", "map", "step_reward", "goal_reward",
                                             "pit_reward", "power_reward", "slip"}));
}

TEST(GridWorldTest, Default3x4LayoutSpacesAndRewards) {
  std::unique_ptr<Env> env = MakeOk({});
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->observation_space(), Space::Discrete(12));
  EXPECT_EQ(env->action_space(), Space::Discrete(4));
  absl::StatusOr<ResetResult> reset = env->Reset(0, {});
  ASSERT_TRUE(reset.ok()) << reset.status();
  EXPECT_EQ(reset->observation, Tensor::Scalar(int64_t{8}));
  EXPECT_EQ(reset->info, (Struct{{"prob", 1.0}}));
  EXPECT_EQ(RenderOk(*env), "...G\n.#.P\n" + Agent('S') + "...\n\n");

  const TransitionModel& model = *env->transition_model();
  ExpectWellFormed(model);
  EXPECT_EQ(model.outcomes(2, kRight), (std::vector<Transition>{{1.0, 3, 1.0, true}}));
  EXPECT_EQ(model.outcomes(11, kUp), (std::vector<Transition>{{1.0, 7, -1.0, true}}));
  EXPECT_EQ(model.outcomes(4, kRight), (std::vector<Transition>{{1.0, 4, 0.0, false}}));  // Wall.
  EXPECT_EQ(model.outcomes(8, kLeft), (std::vector<Transition>{{1.0, 8, 0.0, false}}));   // Edge.
  for (int64_t a = 0; a < 4; ++a) {
    EXPECT_EQ(model.outcomes(3, a), (std::vector<Transition>{{1.0, 3, 0.0, true}}));
    EXPECT_EQ(model.outcomes(7, a), (std::vector<Transition>{{1.0, 7, 0.0, true}}));
  }
}

TEST(GridWorldTest, ValueIterationGivesTheClassicValueTable) {
  // V = 0.81 0.9 1 / 0.73 _ 0.9 / 0.66 0.73 0.81 0.73 with gamma 0.9, for either pit.
  const std::vector<std::pair<int64_t, double>> expected = {
      {0, 0.81}, {1, 0.9},  {2, 1.0},   {4, 0.73},  {6, 0.9},
      {8, 0.66}, {9, 0.73}, {10, 0.81}, {11, 0.73},
  };
  for (const char* preset : {"3x4", "3x4-pit10"}) {
    std::unique_ptr<Env> env = MakeOk({{"preset", preset}});
    ASSERT_NE(env, nullptr);
    const std::vector<double> v = ValueIteration(*env->transition_model(), 0.9);
    for (const auto& [state, value] : expected) {
      EXPECT_DOUBLE_EQ(Round2(v[state]), value) << preset << " state " << state;
    }
    EXPECT_EQ(v[3], 0.0);
    EXPECT_EQ(v[7], 0.0);
  }
}

TEST(GridWorldTest, Pit10PresetPaysMinusTen) {
  std::unique_ptr<Env> env = MakeOk({{"preset", "3x4-pit10"}});
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->transition_model()->outcomes(11, kUp),
            (std::vector<Transition>{{1.0, 7, -10.0, true}}));
  EXPECT_EQ(env->transition_model()->outcomes(2, kRight),
            (std::vector<Transition>{{1.0, 3, 1.0, true}}));
}

TEST(GridWorldTest, FourByFourReachesTheGoal) {
  std::unique_ptr<Env> env = MakeOk({{"preset", "4x4"}});
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->observation_space(), Space::Discrete(16));
  ASSERT_TRUE(env->Reset(3, {}).ok());
  EXPECT_EQ(RenderOk(*env), Agent('S') + "...\n....\n....\n...G\n\n");
  EXPECT_EQ(StepOk(*env, kUp).reward, -1.0);  // A bump costs a step.
  double total = 0.0;
  StepResult last;
  for (int64_t action : {kRight, kRight, kRight, kDown, kDown, kDown}) {
    last = StepOk(*env, action);
    total += last.reward;
    if (!last.terminated) {
      EXPECT_EQ(last.reward, -1.0);
    }
  }
  EXPECT_EQ(ObsOf(last.observation), 15);  // (3, 3)
  EXPECT_EQ(last.reward, 10.0);
  EXPECT_TRUE(last.terminated);
  EXPECT_FALSE(last.truncated);
  EXPECT_EQ(total, 5.0);
}

TEST(GridWorldTest, RobotLayoutMinesPowerAndGoal) {
  std::unique_ptr<Env> env = MakeOk({{"preset", "robot"}});
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->observation_space(), Space::Discrete(25));
  ASSERT_TRUE(env->Reset(0, {}).ok());
  EXPECT_EQ(RenderOk(*env), Agent('S') + ".P..\n.B..P\n.P.B.\n...P.\nP...G\n\n");

  StepResult step = StepOk(*env, kRight);
  EXPECT_EQ(step.reward, -1.0);
  step = StepOk(*env, kRight);  // Onto the mine at (0, 2).
  EXPECT_EQ(ObsOf(step.observation), 2);
  EXPECT_EQ(step.reward, -100.0);
  EXPECT_TRUE(step.terminated);

  // Every mine ends the episode with -100, whichever side it is entered from.
  const TransitionModel& model = *env->transition_model();
  for (int64_t mine : {2, 9, 11, 18, 20}) {
    for (int64_t s = 0; s < 25; ++s) {
      for (int64_t a = 0; a < 4; ++a) {
        for (const Transition& t : model.outcomes(s, a)) {
          if (t.next_state == mine && s != mine) {
            EXPECT_EQ(t.reward, -100.0);
            EXPECT_TRUE(t.terminated);
          }
        }
      }
    }
  }

  // The documented best path takes both power cells: 97 in 8 steps.
  ASSERT_TRUE(env->Reset(0, {}).ok());
  std::vector<double> rewards;
  for (int64_t action : {kDown, kRight, kRight, kDown, kRight, kRight, kDown, kDown}) {
    step = StepOk(*env, action);
    rewards.push_back(step.reward);
  }
  EXPECT_EQ(rewards, (std::vector<double>{-1, 1, -1, -1, 1, -1, -1, 100}));
  EXPECT_TRUE(step.terminated);
  EXPECT_EQ(ObsOf(step.observation), 24);
  // And nothing does better: undiscounted value iteration from the start.
  EXPECT_NEAR(ValueIteration(model, 1.0)[0], 97.0, 1e-9);
}

TEST(GridWorldTest, PowerPaysOnEveryEntryButNotOnABump) {
  std::unique_ptr<Env> env = MakeOk({{"preset", "robot"}, {"map", Strings({"SB", ".G"})}});
  ASSERT_NE(env, nullptr);
  ASSERT_TRUE(env->Reset(0, {}).ok());
  EXPECT_EQ(StepOk(*env, kRight).reward, 1.0);
  EXPECT_EQ(StepOk(*env, kUp).reward, -1.0);  // Bumps the border, stays on B.
  EXPECT_EQ(StepOk(*env, kLeft).reward, -1.0);
  EXPECT_EQ(StepOk(*env, kRight).reward, 1.0);
}

TEST(GridWorldTest, CustomMapAndRewardsOverrideThePreset) {
  std::unique_ptr<Env> env = MakeOk({{"preset", "4x4"},
                                     {"map", Strings({"#S.B", "P..G"})},
                                     {"step_reward", -0.04},
                                     {"goal_reward", 5.0},
                                     {"pit_reward", -3.0},
                                     {"power_reward", 0.5}});
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->observation_space(), Space::Discrete(8));
  absl::StatusOr<ResetResult> reset = env->Reset(1, {});
  ASSERT_TRUE(reset.ok());
  EXPECT_EQ(ObsOf(reset->observation), 1);
  EXPECT_EQ(RenderOk(*env), absl::StrCat("#", Agent('S'), ".B\nP..G\n\n"));
  const TransitionModel& model = *env->transition_model();
  ExpectWellFormed(model);
  EXPECT_EQ(model.outcomes(1, kLeft), (std::vector<Transition>{{1.0, 1, -0.04, false}}));
  EXPECT_EQ(model.outcomes(1, kRight), (std::vector<Transition>{{1.0, 2, -0.04, false}}));
  EXPECT_EQ(model.outcomes(2, kRight), (std::vector<Transition>{{1.0, 3, 0.5, false}}));
  EXPECT_EQ(model.outcomes(3, kDown), (std::vector<Transition>{{1.0, 7, 5.0, true}}));
  EXPECT_EQ(model.outcomes(5, kLeft), (std::vector<Transition>{{1.0, 4, -3.0, true}}));
  EXPECT_EQ(model.outcomes(0, kRight), (std::vector<Transition>{{1.0, 0, 0.0, false}}));  // Wall.
}

TEST(GridWorldTest, SlipOutcomesAreMergedPerNextState) {
  std::unique_ptr<Env> env = MakeOk({{"slip", List{0.8, 0.1, 0.1, 0.0}}});
  ASSERT_NE(env, nullptr);
  const TransitionModel& model = *env->transition_model();
  ExpectWellFormed(model);
  // Up from the start (8): forward to 4, left turn bumps the edge, right turn to 9.
  EXPECT_EQ(model.outcomes(8, kUp), (std::vector<Transition>{
                                        {0.8, 4, 0.0, false},
                                        {0.1, 8, 0.0, false},
                                        {0.1, 9, 0.0, false},
                                    }));
  // Left from 8: forward (Left) and the left turn (Down) both bump the edge, so they merge into
  // one outcome of 0.9; the right turn (Up) goes to 4.
  const std::vector<Transition>& left = model.outcomes(8, kLeft);
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0].next_state, 8);
  EXPECT_NEAR(left[0].probability, 0.9, 1e-15);
  EXPECT_EQ(left[1], (Transition{0.1, 4, 0.0, false}));
  // Right from 6: forward into the pit at 7, the left turn (Up) to 2, the right turn (Down) to 10.
  EXPECT_EQ(model.outcomes(6, kRight), (std::vector<Transition>{
                                           {0.8, 7, -1.0, true},
                                           {0.1, 2, 0.0, false},
                                           {0.1, 10, 0.0, false},
                                       }));
  // Backwards slip: Down from 4 with slip [0, 0, 0, 1] goes up to 0.
  std::unique_ptr<Env> back = MakeOk({{"slip", List{0.0, 0.0, 0.0, 1.0}}});
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->transition_model()->outcomes(4, kDown),
            (std::vector<Transition>{{1.0, 0, 0.0, false}}));
}

TEST(GridWorldTest, SlipFrequenciesMatchTheProbabilities) {
  std::unique_ptr<Env> env = MakeOk(
      {{"map", Strings({"....", ".S..", "....", "...G"})}, {"slip", List{0.8, 0.1, 0.1, 0.0}}});
  ASSERT_NE(env, nullptr);
  constexpr int kSteps = 20000;
  std::map<int64_t, int> counts;
  for (int i = 0; i < kSteps; ++i) {
    ASSERT_TRUE(env->Reset(i == 0 ? std::optional<uint64_t>(2024) : std::nullopt, {}).ok());
    const StepResult step = StepOk(*env, kUp);
    const int64_t next = ObsOf(step.observation);
    ++counts[next];
    const double expected_prob = next == 1 ? 0.8 : 0.1;
    EXPECT_EQ(step.info, (Struct{{"prob", expected_prob}})) << next;
  }
  EXPECT_EQ(counts.size(), 3u);
  EXPECT_NEAR(counts[1] / double{kSteps}, 0.8, 0.01);  // Forward: up to (0, 1).
  EXPECT_NEAR(counts[4] / double{kSteps}, 0.1, 0.01);  // Left turn: (1, 0).
  EXPECT_NEAR(counts[6] / double{kSteps}, 0.1, 0.01);  // Right turn: (1, 2).
}

// A trajectory of (observation, reward, terminated) under a fixed action sequence.
std::vector<std::tuple<int64_t, double, bool>> Trajectory(Env& env, uint64_t seed) {
  std::vector<std::tuple<int64_t, double, bool>> out;
  EXPECT_TRUE(env.Reset(seed, {}).ok());
  Rng actions(7);
  for (int i = 0; i < 200; ++i) {
    const StepResult step = StepOk(env, actions.Integers(0, 4));
    out.emplace_back(ObsOf(step.observation), step.reward, step.terminated);
    if (step.terminated) {
      EXPECT_TRUE(env.Reset(std::nullopt, {}).ok());
    }
  }
  return out;
}

TEST(GridWorldTest, SameSeedSameTrajectory) {
  const Struct kwargs = {{"preset", "robot"}, {"slip", List{0.7, 0.1, 0.1, 0.1}}};
  std::unique_ptr<Env> a = MakeOk(kwargs);
  std::unique_ptr<Env> b = MakeOk(kwargs);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  const auto first = Trajectory(*a, 123);
  EXPECT_EQ(first, Trajectory(*b, 123));
  EXPECT_EQ(first, Trajectory(*a, 123));  // Reseeding the same env replays it.
  EXPECT_NE(first, Trajectory(*b, 124));
}

TEST(GridWorldTest, StepSamplesTheModelLikeCategoricalSample) {
  std::unique_ptr<Env> env = MakeOk({{"preset", "robot"}, {"slip", List{0.6, 0.15, 0.15, 0.1}}});
  ASSERT_NE(env, nullptr);
  const TransitionModel& model = *env->transition_model();
  ExpectWellFormed(model);
  constexpr uint64_t kSeed = 99;
  absl::StatusOr<ResetResult> reset = env->Reset(kSeed, {});
  ASSERT_TRUE(reset.ok());
  Rng reference(kSeed);  // Reset draws nothing; each Step draws one Uniform().
  Rng actions(5);
  int64_t state = ObsOf(reset->observation);
  for (int i = 0; i < 2000; ++i) {
    const int64_t action = actions.Integers(0, 4);
    const std::vector<Transition>& outcomes = model.outcomes(state, action);
    const double u = reference.Uniform();
    size_t expected = 0;
    double cumulative = 0.0;
    for (size_t k = 0; k < outcomes.size(); ++k) {
      cumulative += outcomes[k].probability;
      if (cumulative > u) {
        expected = k;
        break;
      }
    }
    const StepResult step = StepOk(*env, action);
    const Transition& t = outcomes[expected];
    ASSERT_EQ(ObsOf(step.observation), t.next_state) << "step " << i;
    EXPECT_EQ(step.reward, t.reward);
    EXPECT_EQ(step.terminated, t.terminated);
    EXPECT_EQ(step.info, (Struct{{"prob", t.probability}}));
    state = t.next_state;
    if (step.terminated) {
      reset = env->Reset(std::nullopt, {});
      ASSERT_TRUE(reset.ok());
      state = ObsOf(reset->observation);
    }
  }
}

TEST(GridWorldTest, TheModelIsBuiltOnlyWhenAskedAndStepsFollowItEitherWay) {
  const Struct kwargs = {{"preset", "robot"}, {"slip", List{0.7, 0.1, 0.1, 0.1}}};
  std::unique_ptr<Env> asked = MakeOk(kwargs);
  std::unique_ptr<Env> never_asked = MakeOk(kwargs);
  ASSERT_TRUE(asked && never_asked);
  EXPECT_TRUE(never_asked->has_transition_model());
  ASSERT_NE(asked->transition_model(), nullptr);
  EXPECT_EQ(asked->transition_model(), asked->transition_model());  // built once
  EXPECT_EQ(Trajectory(*asked, 7), Trajectory(*never_asked, 7));
  // Through the registry's wrappers too, without building it.
  std::unique_ptr<Env> registered = MakeRegistered();
  ASSERT_NE(registered, nullptr);
  EXPECT_TRUE(registered->has_transition_model());
}

// This process's resident set in KiB (VmRSS in /proc/self/status), or -1.
int64_t ResidentKib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      int64_t kib = -1;
      status >> kib;
      return kib;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return -1;
}

TEST(GridWorldTest, AMadeEnvironmentHoldsNoTransitionModelUntilOneIsAsked) {
  // Ten 100x100 maps with four-way slip: their models would hold 66 MB, their maps 150 KB.
  constexpr int kEnvs = 10;
  std::vector<std::string> big(100, std::string(100, '.'));
  big[0][0] = 'S';
  big[99][99] = 'G';
  const Struct kwargs = {{"map", Strings(big)}, {"slip", List{0.7, 0.1, 0.1, 0.1}}};
  const int64_t before_kib = ResidentKib();
  ASSERT_GT(before_kib, 0);
  std::vector<std::unique_ptr<Env>> envs;
  for (int i = 0; i < kEnvs; ++i) {
    envs.push_back(MakeOk(kwargs));
    ASSERT_NE(envs.back(), nullptr);
    ASSERT_TRUE(envs.back()->Reset(static_cast<uint64_t>(i), {}).ok());
    StepOk(*envs.back(), kRight);
  }
  const int64_t made_kib = ResidentKib();
  EXPECT_LT(made_kib - before_kib, 8 << 10) << "made: " << before_kib << " -> " << made_kib;
  // Asked for, the models are built, and the measure sees them.
  for (const std::unique_ptr<Env>& env : envs) ASSERT_NE(env->transition_model(), nullptr);
  const int64_t built_kib = ResidentKib();
  EXPECT_GT(built_kib - made_kib, 30 << 10) << "built: " << made_kib << " -> " << built_kib;
}

TEST(GridWorldTest, WhatAnEnvironmentHoldsGrowsWithItsCellsAndSlip) {
  auto held = [](const Struct& given) {
    absl::StatusOr<Kwargs> kwargs = Kwargs::Parse("GridWorld-v0", GridWorldSpec().kwargs, given);
    EXPECT_TRUE(kwargs.ok()) << kwargs.status();
    return GridWorldSpec().held_bytes(kwargs->values());
  };
  // 1 KiB fixed, 3 rows of 4 cells in std::string, 12 states x 4 actions of one outcome each.
  EXPECT_EQ(held({}), 1024 + 3 * 32 + 12 * 4 * (24 + 32 + 16));
  std::vector<std::string> big(100, std::string(100, '.'));
  big[0][0] = 'S';
  big[99][99] = 'G';
  // 100 rows of 100 cells on the heap, 10,000 states x 4 actions of up to four outcomes.
  EXPECT_EQ(held({{"map", Strings(big)}, {"slip", List{0.7, 0.1, 0.1, 0.1}}}),
            1024 + 100 * (32 + 101 + 16) + 10000 * 4 * (24 + 4 * 32 + 16));
  EXPECT_LT(held({{"map", Strings(big)}}),
            held({{"map", Strings(big)}, {"slip", List{0.8, 0.1, 0.1, 0.0}}}));
}

TEST(GridWorldTest, RenderShowsTheAgentAndTheLastAction) {
  std::unique_ptr<Env> env = MakeOk({});
  ASSERT_NE(env, nullptr);
  ASSERT_TRUE(env->Reset(0, {}).ok());
  StepOk(*env, kUp);
  EXPECT_EQ(RenderOk(*env), "...G\n" + Agent('.') + "#.P\nS...\n  (Up)\n");
  StepOk(*env, kRight);  // Into the wall: stays.
  EXPECT_EQ(RenderOk(*env), "...G\n" + Agent('.') + "#.P\nS...\n  (Right)\n");
  EXPECT_EQ(Agent('S'), "\x1b[41mS\x1b[0m");
}

TEST(GridWorldTest, ResetRejectsOptions) {
  std::unique_ptr<Env> env = MakeRegistered();
  ASSERT_NE(env, nullptr);
  absl::StatusOr<ResetResult> reset = env->Reset(0, {{"start", 3}});
  EXPECT_EQ(reset.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(reset.status().message(),
                                "GridWorld-v0: unknown reset option 'start'; GridWorld-v0 takes no "
                                "reset options"))
      << reset.status();
  // The refused Reset started no episode.
  EXPECT_EQ(env->Step(Tensor::Scalar(kUp)).status().code(), absl::StatusCode::kFailedPrecondition);
}

struct KwargErrorCase {
  const char* name;
  Struct given;
  const char* kwarg;
  const char* problem;
};

TEST(GridWorldTest, BadKwargsAreInvalidArgumentsNamingTheKwarg) {
  const std::vector<KwargErrorCase> cases = {
      {"unknown preset", {{"preset", "5x5"}}, "'preset'", "must be one of"},
      {"ragged", {{"map", Strings({"S..", "..", "..G"})}}, "'map'", "ragged"},
      {"unknown char", {{"map", Strings({"S.x", "..G"})}}, "'map'", "unknown character 'x'"},
      {"no start", {{"map", Strings({"...", "..G"})}}, "'map'", "no start"},
      {"two starts", {{"map", Strings({"S.S", "..G"})}}, "'map'", "more than one start"},
      {"empty", {{"map", List{}}}, "'map'", "at least one row"},
      {"empty row", {{"map", Strings({""})}}, "'map'", "at least one row"},
      {"no terminal", {{"map", Strings({"S..", "..."})}}, "'map'", "reachable"},
      {"walled off", {{"map", Strings({"S#G"})}}, "'map'", "reachable"},
      {"too large", {{"map", Strings(std::vector<std::string>(101, "S"))}}, "'map'", "at most"},
      {"not strings", {{"map", List{1.0}}}, "'map'", "list of string"},
      {"slip length", {{"slip", List{0.5, 0.5}}}, "'slip'", "4 values"},
      {"slip sum", {{"slip", List{0.8, 0.1, 0.1, 0.1}}}, "'slip'", "sum to 1"},
      {"slip negative", {{"slip", List{0.9, -0.1, 0.2, 0.0}}}, "'slip'", "in [0, 1]"},
      {"reward type", {{"step_reward", "cheap"}}, "'step_reward'", "must be a double"},
      {"reward infinite",
       {{"goal_reward", std::numeric_limits<double>::infinity()}},
       "'goal_reward'",
       "finite"},
      {"unknown kwarg", {{"slippery", true}}, "'slippery'", "unknown kwarg"},
  };
  for (const KwargErrorCase& c : cases) {
    absl::StatusOr<std::unique_ptr<Env>> env = Make(c.given);
    EXPECT_EQ(env.status().code(), absl::StatusCode::kInvalidArgument) << c.name;
    EXPECT_TRUE(absl::StrContains(env.status().message(), c.kwarg))
        << c.name << ": " << env.status();
    EXPECT_TRUE(absl::StrContains(env.status().message(), c.problem))
        << c.name << ": " << env.status();
  }
}

TEST(GridWorldTest, SlipWithinToleranceIsAccepted) {
  EXPECT_NE(MakeOk({{"slip", List{0.8, 0.1, 0.1 + 1e-12, 0.0}}}), nullptr);
}

}  // namespace
}  // namespace gymrpc::envs
