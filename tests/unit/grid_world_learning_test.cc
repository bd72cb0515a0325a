// Q-learning against the planner on every GridWorld preset, with and without slip: after a
// fixed budget per case, the greedy policy Q-learning learned is worth, from every cell an
// episode can be in (every state but the goal, the pits and walls), exactly what the optimal
// policy value iteration computes — evaluated on the published model, so slip needs no
// sampling in the check.
//
// The settings, and why (the robot with slip is the hard case):
//  - Step sizes per visit (learning_rate_unit=visits): 1 / (1 + n(s, a))^0.9. One rate per
//    episode decays for every pair at once, so the pairs the agent rarely reaches (the robot's
//    route past the power cells, between the mines) freeze at half-learned values and the
//    greedy policy shuns that route: with the previous 0.5 e^(-0.0005 t), floor 0.01, over
//    10,000 episodes, it was worth 0.48 to 4.87 from the start in 12 runs, never the planner's
//    4.89. Counting each pair's own updates lets every pair average its targets. The power 1
//    (the plain average) keeps the first, poorly bootstrapped targets too long: the robot's
//    state 10 (row 2, column 0), whose best move is a bump into the border (a self-loop), stays
//    undervalued.
//  - Softmax exploration at a temperature of 20 (from 100 at first): the robot's state 17 (row 3,
//    column 2) has two moves 0.23 apart (down 38.67, left 38.44) and down risks a mine (-100) with
//    probability 0.1, so telling them apart takes some 10^5 samples of down. Epsilon-greedy
//    tries whichever looks worse only epsilon / 4 of the time and still fails on such near
//    ties after 2,000,000 episodes; softmax tries both about evenly and the mines almost never.
//    That sample count is what the robot's budget pays for.
//  - The agent and its environments get the same seed, as gymrpc-train gives them: the agent's
//    generators draw from streams of their own (rl/agents/rng_streams.h). When its
//    exploration drew from Rng(seed) itself, the environment's slip draw each step was the
//    agent's softmax draw of that step, and the agent learned a world whose slips followed its
//    choices.
// Measured, with agent seed k and environment seed k + 1000, the greedy policy checked against
// the planner every 500 episodes (k = 1..20), the last check at which some k still failed: 3x4
// with slip 49,000 episodes, 3x4-pit10 with slip 8,500, 4x4 with slip 3,000, the robot 6,500,
// the other three 500 or fewer; each budget below is at least twice that, and k = 1001..1100
// all pass at it. The robot with slip, checked every 250,000 episodes (k = 401..440): 13 of 40
// fail at 250,000, 2 at 1,000,000, 1 at 2,000,000 and none at 3,000,000, so a few runs in a
// hundred still get state 17 wrong at this budget (with this test's seeds it is right at every
// check from 100,000 on, every 50,000, but the one at 1,900,000). Runtime: the robot with slip
// is some 39 million steps, most of the test's run time (in a Release build on the shared 2-core
// machine, 14.4 s of 16.5 s while other builds ran; training runs at 3 to 4.4 million steps a
// second).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rl/agents/make_agent.h"
#include "rl/agents/planning.h"
#include "rl/train/loop.h"
#include "tests/unit/test_envs.h"

namespace gymrpc::agents {
namespace {

constexpr double kDiscount = 0.9;
constexpr uint64_t kSeed = 1;

// V^pi(s) for a deterministic policy, by iterating its Bellman equation to convergence.
std::vector<double> EvaluatePolicy(const TransitionModel& model,
                                   const std::vector<int64_t>& policy) {
  std::vector<double> values(model.num_states(), 0.0);
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double change = 0.0;
    for (int64_t s = 0; s < model.num_states(); ++s) {
      double value = 0.0;
      for (const Transition& t : model.outcomes(s, policy[s])) {
        value +=
            t.probability * (t.reward + (t.terminated ? 0.0 : kDiscount * values[t.next_state]));
      }
      change = std::max(change, std::abs(value - values[s]));
      values[s] = value;
    }
    if (change < 1e-12) break;
  }
  return values;
}

// Goal, pit and wall cells: every action stays put for sure. No episode is ever in one (it
// ends on entering a goal or pit), so there is no policy to check there.
bool Absorbing(const TransitionModel& model, int64_t state) {
  for (int64_t a = 0; a < model.num_actions(); ++a) {
    const std::vector<Transition>& outcomes = model.outcomes(state, a);
    if (outcomes.size() != 1 || outcomes.front().next_state != state) return false;
  }
  return true;
}

struct Case {
  std::string preset;
  bool slip;
  int64_t episodes;
};

class GridWorldLearningTest : public ::testing::TestWithParam<Case> {};

TEST_P(GridWorldLearningTest, QLearningsGreedyPolicyIsWorthThePlannersFromEveryCell) {
  const Case& param = GetParam();
  Struct kwargs = {{"preset", param.preset}};
  if (param.slip) kwargs["slip"] = List{0.8, 0.1, 0.1, 0.0};
  auto make = [&] {
    envs::Registry registry;
    EXPECT_TRUE(envs::RegisterToyTextEnvs(registry).ok());
    return std::make_unique<testing::InProcessEnv>(*registry.Make("GridWorld-v0", kwargs));
  };
  std::unique_ptr<testing::InProcessEnv> env = make();
  std::unique_ptr<testing::InProcessEnv> eval_env = make();
  const TransitionModel& model = env->model();
  absl::StatusOr<PlanningResult> optimal = ValueIteration(model, {.discount = kDiscount});
  ASSERT_TRUE(optimal.ok()) << optimal.status();
  const int64_t start = env->Reset(0, {})->observation.AsInt64(0);

  Hyperparameters hyperparameters({{"learning_rate", "1"},
                                   {"learning_rate_unit", "visits"},
                                   {"learning_rate_schedule", "polynomial"},
                                   {"learning_rate_decay", "0.9"},
                                   {"discount", "0.9"},
                                   {"exploration", "softmax"},
                                   {"temperature", "100"},
                                   {"temperature_min", "20"},
                                   {"temperature_decay", "0.0001"}});
  absl::StatusOr<std::unique_ptr<Agent>> agent = MakeAgent(
      "q_learning", env->observation_space(), env->action_space(), hyperparameters, kSeed);
  ASSERT_TRUE(agent.ok()) << agent.status();
  ASSERT_TRUE(train::Train(*env, *eval_env, **agent,
                           {.max_episodes = param.episodes, .seed = kSeed, .eval_episodes = 1})
                  .ok());

  std::vector<int64_t> greedy(model.num_states());
  for (int64_t s = 0; s < model.num_states(); ++s) {
    greedy[s] = (*agent)->Act(Tensor::Scalar(s), /*explore=*/false).AsInt64(0);
  }
  const std::vector<double> learned = EvaluatePolicy(model, greedy);
  ASSERT_FALSE(Absorbing(model, start));
  for (int64_t s = 0; s < model.num_states(); ++s) {
    if (Absorbing(model, s)) continue;
    EXPECT_NEAR(learned[s], optimal->values[s], 1e-6)
        << param.preset << (param.slip ? " with slip" : "") << ", from state " << s
        << (s == start ? " (the start)" : "") << ": greedy action " << greedy[s]
        << ", the planner's " << optimal->policy[s];
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryPreset, GridWorldLearningTest,
    ::testing::Values(Case{"3x4", false, 5'000}, Case{"3x4", true, 100'000},
                      Case{"3x4-pit10", false, 5'000}, Case{"3x4-pit10", true, 20'000},
                      Case{"4x4", false, 5'000}, Case{"4x4", true, 10'000},
                      Case{"robot", false, 20'000}, Case{"robot", true, 2'000'000}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      std::string name = param_info.param.preset + (param_info.param.slip ? "_slip" : "");
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

}  // namespace
}  // namespace gymrpc::agents
