// Learning, measured: the agents train against the real server over loopback with fixed seeds
// and budgets, and must reach the targets (CTest label "learning").
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numeric>

#include "client_cpp/agents/make_agent.h"
#include "client_cpp/agents/planning.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/train/loop.h"
#include "tests/integration/shared_server_test.h"

namespace gymrpc::agents {
namespace {

class LearningTest : public testing::SharedServerTest {};

// Taxi's 300 starting states: passenger at a stand (0-3), destination another stand.
std::vector<int64_t> TaxiStartStates() {
  std::vector<int64_t> states;
  for (int64_t s = 0; s < 500; ++s) {
    const int64_t destination = s % 4;
    const int64_t passenger = (s / 4) % 5;
    if (passenger < 4 && passenger != destination) states.push_back(s);
  }
  return states;
}

// The undiscounted return of following `agent` greedily from `state` in a deterministic model,
// for at most the 200 steps of Taxi's time limit.
double GreedyReturn(Agent& agent, const TransitionModel& model, int64_t state) {
  double total = 0.0;
  for (int t = 0; t < 200; ++t) {
    const int64_t action = agent.Act(Tensor::Scalar(state), /*explore=*/false).AsInt64(0);
    const Transition& outcome = model.outcomes(state, action).front();
    total += outcome.reward;
    if (outcome.terminated) break;
    state = outcome.next_state;
  }
  return total;
}

TEST_F(LearningTest, ValueIterationOverTheWireGivesTheSlidesTable) {
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie("GridWorld-v0", {{"preset", "3x4"}});
  ASSERT_NE(env, nullptr);
  absl::StatusOr<TransitionModel> model = env->GetTransitionModel();
  ASSERT_TRUE(model.ok()) << model.status();
  absl::StatusOr<PlanningResult> plan = ValueIteration(*model, {.discount = 0.9});
  ASSERT_TRUE(plan.ok()) << plan.status();
  // Row-major 3x4, the wall at (1, 1) and the two terminal cells at (0, 3), (1, 3).
  const std::vector<std::pair<int, double>> expected = {{0, 0.81}, {1, 0.9},   {2, 1.0},
                                                        {4, 0.73}, {6, 0.9},   {8, 0.66},
                                                        {9, 0.73}, {10, 0.81}, {11, 0.73}};
  for (const auto& [state, value] : expected) {
    EXPECT_NEAR(plan->values[state], value, 0.005) << "state " << state;
  }
  // The greedy policy walks from the start (2, 0) to the goal in the shortest 5 steps (two
  // shortest paths tie; the planner takes the lower action index).
  int64_t state = 8;
  int steps = 0;
  for (bool done = false; !done && steps < 20; ++steps) {
    const Transition& outcome = model->outcomes(state, plan->policy[state]).front();
    done = outcome.terminated;
    if (done) {
      EXPECT_EQ(outcome.reward, 1.0);
    }
    state = outcome.next_state;
  }
  EXPECT_EQ(steps, 5);
  EXPECT_EQ(state, 3);
}

TEST_F(LearningTest, QLearningOnTaxiBecomesOptimalFromEveryStartState) {
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie("Taxi-v3");
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie("Taxi-v3");
  ASSERT_TRUE(env && eval_env);
  absl::StatusOr<TransitionModel> model = env->GetTransitionModel();
  ASSERT_TRUE(model.ok()) << model.status();
  absl::StatusOr<PlanningResult> optimal = ValueIteration(*model, {.discount = 1.0});
  ASSERT_TRUE(optimal.ok()) << optimal.status();
  const std::vector<int64_t> starts = TaxiStartStates();
  double optimal_mean = 0.0;
  for (int64_t s : starts) optimal_mean += optimal->values[s] / starts.size();
  EXPECT_NEAR(optimal_mean, 7.93, 0.005);

  // Optimal from every start within 660 to 860 episodes for seeds 0-4 in-process
  // (tests/unit/tabular_agents_test.cc); 2000 leaves room.
  constexpr int kEpisodes = 2000;
  int optimal_seeds = 0;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    // The seed article's settings, but epsilon never below 0.1: at 0, a rarely visited
    // state's underestimated best action is never tried again.
    Hyperparameters hyperparameters({{"learning_rate", "0.5"},
                                     {"discount", "0.95"},
                                     {"epsilon_schedule", "linear"},
                                     {"epsilon_decay_episodes", "5000"},
                                     {"epsilon_min", "0.1"}});
    absl::StatusOr<std::unique_ptr<Agent>> agent = MakeAgent(
        "q_learning", env->observation_space(), env->action_space(), hyperparameters, seed);
    ASSERT_TRUE(agent.ok()) << agent.status();
    absl::StatusOr<train::TrainingResult> result = train::Train(
        *env, *eval_env, **agent, {.max_episodes = kEpisodes, .seed = seed, .eval_episodes = 10});
    ASSERT_TRUE(result.ok()) << result.status();
    int suboptimal = 0;
    for (int64_t s : starts) {
      if (GreedyReturn(**agent, *model, s) < optimal->values[s] - 1e-9) ++suboptimal;
    }
    std::cout << "q_learning seed " << seed << ": suboptimal from " << suboptimal
              << " of 300 start states after " << kEpisodes << " episodes\n";
    if (suboptimal == 0) ++optimal_seeds;
  }
  EXPECT_GE(optimal_seeds, 4);
}

TEST_F(LearningTest, SarsaOnTaxiReachesAGreedyMeanOf7Point5) {
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie("Taxi-v3");
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie("Taxi-v3");
  ASSERT_TRUE(env && eval_env);
  // SARSA's on-policy targets are noisier: a smaller step (0.5 never reaches 7.5).
  Hyperparameters hyperparameters({{"learning_rate", "0.2"}, {"discount", "0.99"}});
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent("sarsa", env->observation_space(), env->action_space(), hyperparameters, 0);
  ASSERT_TRUE(agent.ok()) << agent.status();
  absl::StatusOr<train::TrainingResult> result = train::Train(
      *env, *eval_env, **agent, {.max_episodes = 3000, .seed = 0, .eval_episodes = 100});
  ASSERT_TRUE(result.ok()) << result.status();
  std::cout << "sarsa: greedy mean " << result->final_evaluation.mean_return << " over 100\n";
  EXPECT_GE(result->final_evaluation.mean_return, 7.5);
}

TEST_F(LearningTest, DqnOverTheWireBalancesCartPole) {
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie("CartPole-v1");
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie("CartPole-v1");
  ASSERT_TRUE(env && eval_env);
  // Stable-Baselines3 zoo's CartPole-v1 settings, with a 64-64 network.
  Hyperparameters hyperparameters({{"hidden", "64,64"},
                                   {"learning_rate", "2.3e-3"},
                                   {"batch_size", "64"},
                                   {"learning_starts", "1000"},
                                   {"target_update_interval", "10"},
                                   {"train_frequency", "256"},
                                   {"gradient_steps", "128"},
                                   {"epsilon_decay_steps", "8000"},
                                   {"epsilon_min", "0.04"}});
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent("dqn", env->observation_space(), env->action_space(), hyperparameters, 0);
  ASSERT_TRUE(agent.ok()) << agent.status();
  absl::StatusOr<train::TrainingResult> result =
      train::Train(*env, *eval_env, **agent,
                   {.max_steps = 50000, .seed = 0, .eval_every_steps = 2500, .eval_episodes = 10});
  ASSERT_TRUE(result.ok()) << result.status();
  std::cout << "dqn: best evaluation " << result->best_eval_mean_return << " at step "
            << result->best_eval_step << "; kept policy on fresh seeds "
            << result->final_evaluation.mean_return << "\n";
  EXPECT_GE(result->best_eval_mean_return, 475);
  EXPECT_GE(result->final_evaluation.mean_return, 475);
}

TEST_F(LearningTest, DdpgOverTheWireSwingsThePendulumUp) {
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie("Pendulum-v1");
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie("Pendulum-v1");
  ASSERT_TRUE(env && eval_env);
  Hyperparameters hyperparameters({{"hidden", "64,64"},
                                   {"discount", "0.98"},
                                   {"learning_starts", "1000"},
                                   {"batch_size", "128"},
                                   {"noise_sigma", "0.1"}});
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent("ddpg", env->observation_space(), env->action_space(), hyperparameters, 0);
  ASSERT_TRUE(agent.ok()) << agent.status();
  absl::StatusOr<train::TrainingResult> result =
      train::Train(*env, *eval_env, **agent,
                   {.max_steps = 20000, .seed = 0, .eval_every_steps = 2000, .eval_episodes = 10});
  ASSERT_TRUE(result.ok()) << result.status();
  std::cout << "ddpg: best evaluation " << result->best_eval_mean_return << " at step "
            << result->best_eval_step << "; kept policy on fresh seeds "
            << result->final_evaluation.mean_return << "\n";
  EXPECT_GE(result->final_evaluation.mean_return, -200);
}

}  // namespace
}  // namespace gymrpc::agents
