#include "rl/agents/planning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_format.h"
#include "common/gym_types.h"
#include "common/value.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"

namespace gymrpc::agents {
namespace {

constexpr int64_t kLeft = 0;
constexpr int64_t kRight = 2;
constexpr int64_t kUp = 3;

// The model of a registered toy-text environment (planning tests may use envs/ in-process).
TransitionModel ModelOf(const std::string& id, const Struct& kwargs = {}) {
  envs::Registry registry;
  EXPECT_TRUE(envs::RegisterToyTextEnvs(registry).ok());
  absl::StatusOr<std::unique_ptr<envs::Env>> env = registry.Make(id, kwargs);
  if (!env.ok() || (*env)->transition_model() == nullptr) {
    std::fprintf(stderr, "no model for %s: %s\n", id.c_str(), env.status().ToString().c_str());
    std::abort();
  }
  return *(*env)->transition_model();
}

PlanningResult Plan(bool policy_iteration, const TransitionModel& model,
                    const PlanningOptions& options) {
  absl::StatusOr<PlanningResult> result =
      policy_iteration ? PolicyIteration(model, options) : ValueIteration(model, options);
  if (!result.ok()) {
    std::fprintf(stderr, "planning failed: %s\n", result.status().ToString().c_str());
    std::abort();
  }
  return *std::move(result);
}

double Round2(double x) { return std::round(x * 100.0) / 100.0; }

// Two states. State 0: action 0 ends the episode with reward 1 (landing on state 1, whose value
// must not be added); action 1 moves to state 1 with reward 0. State 1 loops on itself with
// reward 0.5 under either action, so V(1) = 0.5 / (1 - gamma).
TransitionModel TerminalModel() {
  TransitionModel model(2, 2);
  model.mutable_outcomes(0, 0) = {{1.0, 1, 1.0, true}};
  model.mutable_outcomes(0, 1) = {{1.0, 1, 0.0, false}};
  model.mutable_outcomes(1, 0) = {{1.0, 1, 0.5, false}};
  model.mutable_outcomes(1, 1) = {{1.0, 1, 0.5, false}};
  return model;
}

TEST(PlanningTest, TerminalOutcomesDoNotBootstrap) {
  for (bool policy_iteration : {false, true}) {
    const PlanningResult r = Plan(policy_iteration, TerminalModel(), {.discount = 0.9});
    EXPECT_NEAR(r.values[1], 5.0, 1e-8);
    EXPECT_NEAR(r.q(0, 0), 1.0, 1e-12);  // Not 1 + 0.9 * 5.
    EXPECT_NEAR(r.q(0, 1), 4.5, 1e-8);
    EXPECT_NEAR(r.values[0], 4.5, 1e-8);
    EXPECT_EQ(r.policy, (std::vector<int64_t>{1, 0}));  // State 1: a tie, so action 0.
  }
  // With a small discount, ending now is better.
  const PlanningResult myopic = Plan(false, TerminalModel(), {.discount = 0.1});
  EXPECT_EQ(myopic.policy[0], 0);
  EXPECT_NEAR(myopic.values[0], 1.0, 1e-12);
}

TEST(PlanningTest, StochasticOutcomesAreWeightedByTheirProbability) {
  // One decision: action 0 pays 1 surely; action 1 pays 4 with probability 0.25 and 0
  // otherwise, both ending the episode; action 2 ties with action 0.
  TransitionModel model(2, 3);
  model.mutable_outcomes(0, 0) = {{1.0, 1, 1.0, true}};
  model.mutable_outcomes(0, 1) = {{0.25, 1, 4.0, true}, {0.75, 1, 0.0, true}};
  model.mutable_outcomes(0, 2) = {{1.0, 1, 1.0, true}};
  model.mutable_outcomes(0, 1)[0].reward = 3.6;
  for (bool policy_iteration : {false, true}) {
    const PlanningResult r = Plan(policy_iteration, model, {.discount = 0.5});
    EXPECT_NEAR(r.q(0, 1), 0.9, 1e-15);
    EXPECT_EQ(r.policy[0], 0);  // Ties with action 2 go to the lowest index.
    // State 1 has no outcomes: worth 0.
    EXPECT_EQ(r.values[1], 0.0);
  }
}

TEST(PlanningTest, ValueIterationReproducesThe3x4TableAndPolicy) {
  const TransitionModel model = ModelOf("GridWorld-v0", {{"preset", "3x4"}});
  // V = 0.81 0.9 1 / 0.73 _ 0.9 / 0.66 0.73 0.81 0.73, gamma 0.9, as in the lecture slides
  // *Embedded AI – DRL for intelligent robotics*.
  const std::vector<std::pair<int64_t, double>> expected = {
      {0, 0.81}, {1, 0.9},  {2, 1.0},   {4, 0.73},  {6, 0.9},
      {8, 0.66}, {9, 0.73}, {10, 0.81}, {11, 0.73},
  };
  // Right, Right, Right to the goal; Up the left and middle columns; from the bottom right,
  // Left (Up would enter the pit). At the start (state 8) Up and Right tie at 0.9 * 0.729, so
  // Right, the lower index; terminal and wall cells tie at 0: Left.
  const std::vector<int64_t> expected_policy = {kRight, kRight, kRight, kLeft,  kUp, kLeft,
                                                kUp,    kLeft,  kRight, kRight, kUp, kLeft};
  for (bool policy_iteration : {false, true}) {
    const PlanningResult r = Plan(policy_iteration, model, {.discount = 0.9});
    for (const auto& [state, value] : expected) {
      EXPECT_DOUBLE_EQ(Round2(r.values[static_cast<size_t>(state)]), value) << state;
    }
    EXPECT_EQ(r.values[3], 0.0);
    EXPECT_EQ(r.values[7], 0.0);
    EXPECT_EQ(r.policy, expected_policy) << (policy_iteration ? "policy" : "value");
    EXPECT_GT(r.iterations, 0);
    EXPECT_GE(r.sweeps, r.iterations);
  }
}

// VI and PI agree on V and Q within 1e-6, and each one's greedy action is optimal for the
// other (policies may differ only between actions within 1e-6).
void ExpectAgree(const TransitionModel& model, double discount, const std::string& label) {
  const PlanningOptions options = {.discount = discount, .tolerance = 1e-11};
  const PlanningResult vi = Plan(false, model, options);
  const PlanningResult pi = Plan(true, model, options);
  double worst = 0.0;
  for (int64_t s = 0; s < model.num_states(); ++s) {
    const auto i = static_cast<size_t>(s);
    worst = std::max(worst, std::abs(vi.values[i] - pi.values[i]));
    for (int64_t a = 0; a < model.num_actions(); ++a) {
      worst = std::max(worst, std::abs(vi.q(s, a) - pi.q(s, a)));
    }
    EXPECT_GE(vi.q(s, pi.policy[i]), vi.values[i] - 1e-6) << label << " state " << s;
    EXPECT_GE(pi.q(s, vi.policy[i]), pi.values[i] - 1e-6) << label << " state " << s;
  }
  EXPECT_LT(worst, 1e-6) << label;
  EXPECT_GE(pi.sweeps, pi.iterations) << label;
  std::printf("%-22s VI %4ld sweeps | PI %2ld policies, %5ld sweeps | max |VI - PI| %.1e\n",
              label.c_str(), static_cast<long>(vi.iterations), static_cast<long>(pi.iterations),
              static_cast<long>(pi.sweeps), worst);
}

TEST(PlanningTest, ValueAndPolicyIterationAgreeOnEveryGridWorld) {
  for (const char* preset : {"3x4", "3x4-pit10", "4x4", "robot"}) {
    for (bool slip : {false, true}) {
      Struct kwargs = {{"preset", preset}};
      if (slip) kwargs["slip"] = List{0.8, 0.1, 0.1, 0.0};
      const TransitionModel model = ModelOf("GridWorld-v0", kwargs);
      for (double discount : {0.9, 0.99}) {
        ExpectAgree(model, discount,
                    absl::StrFormat("%s%s %g", preset, slip ? " slip" : "", discount));
      }
    }
  }
}

TEST(PlanningTest, ValueAndPolicyIterationAgreeOnTaxi) {
  const TransitionModel model = ModelOf("Taxi-v3");
  ExpectAgree(model, 0.95, "Taxi 0.95");
  ExpectAgree(model, 0.99, "Taxi 0.99");
}

TEST(PlanningTest, UndiscountedTaxiValuesAreTheOptimalReturns) {
  // Undiscounted value iteration converges on Taxi (every state can reach a drop-off), and
  // V(s) is the best return from s. Over the 300 starting states (passenger at a stand, not
  // the destination) the mean is 7.93.
  const TransitionModel model = ModelOf("Taxi-v3");
  const PlanningResult r = Plan(false, model, {.discount = 1.0});
  double total = 0.0;
  int starts = 0;
  for (int64_t s = 0; s < 500; ++s) {
    const int64_t destination = s % 4;
    const int64_t passenger = (s / 4) % 5;
    if (passenger == 4 || passenger == destination) continue;
    ++starts;
    total += r.values[static_cast<size_t>(s)];
    // Follow the greedy policy: the return equals the value.
    int64_t state = s;
    double ret = 0.0;
    for (int step = 0; step < 200; ++step) {
      const Transition& t = model.outcomes(state, r.policy[static_cast<size_t>(state)])[0];
      ret += t.reward;
      state = t.next_state;
      if (t.terminated) break;
    }
    EXPECT_NEAR(ret, r.values[static_cast<size_t>(s)], 1e-9) << s;
  }
  EXPECT_EQ(starts, 300);
  EXPECT_NEAR(total / starts, 7.93, 1e-9);
}

TEST(PlanningTest, BadInputsAreErrors) {
  const TransitionModel model = TerminalModel();
  auto expect_invalid = [](const absl::StatusOr<PlanningResult>& result,
                           const std::string& needle) {
    ASSERT_FALSE(result.ok()) << needle;
    EXPECT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(absl::StrContains(result.status().message(), needle)) << result.status();
  };
  expect_invalid(ValueIteration(model, {.discount = 1.5}), "discount 1.5");
  expect_invalid(ValueIteration(model, {.discount = -0.1}), "discount -0.1");
  expect_invalid(PolicyIteration(model, {.discount = 1.0}), "policy iteration needs");
  expect_invalid(ValueIteration(model, {.tolerance = 0.0}), "tolerance 0");
  expect_invalid(ValueIteration(TransitionModel(0, 2)), "0 states x 2 actions");

  TransitionModel out_of_range = TerminalModel();
  out_of_range.mutable_outcomes(1, 1) = {{1.0, 2, 0.0, false}};
  expect_invalid(PolicyIteration(out_of_range),
                 "state 1 action 1 has an outcome with next state 2");
  TransitionModel negative = TerminalModel();
  negative.mutable_outcomes(0, 1)[0].probability = -0.5;
  expect_invalid(ValueIteration(negative), "probability -0.5");
}

TEST(PlanningTest, NotConvergingWithinTheSweepsIsAnError) {
  // Undiscounted, state 1 loops forever with reward 0.5: its value grows without bound.
  absl::StatusOr<PlanningResult> result =
      ValueIteration(TerminalModel(), {.discount = 1.0, .max_sweeps = 500});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_TRUE(absl::StrContains(result.status().message(), "did not converge in 500 sweeps"))
      << result.status();
  result = PolicyIteration(TerminalModel(), {.discount = 0.999999, .max_sweeps = 50});
  ASSERT_FALSE(result.ok());
  EXPECT_TRUE(absl::StrContains(result.status().message(), "policy evaluation"));
}

}  // namespace
}  // namespace gymrpc::agents
