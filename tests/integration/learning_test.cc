// Learning, measured: the agents train against the real server over loopback with fixed seeds
// and budgets, and must reach fixed targets: a greedy return, a tracking error near the PID's
// (CTest label "learning"). The default suite trains the seed-sweeping agents on seed 0 only;
// the tests named "...FiveSeeds" train seeds 0-4 and need 4 of them (label "five_seeds", which
// scripts/test leaves out unless asked: `ctest -L five_seeds`).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numeric>

#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/planning.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/train/evaluation.h"
#include "rl/train/loop.h"
#include "rl/train/vector_loop.h"
#include "tests/integration/shared_server_test.h"

namespace gymrpc::agents {
namespace {

// The settings of rl/agents/tuned_hyperparameters.h, which the README quotes.
Hyperparameters Tuned(const std::string& agent, const std::string& env_id) {
  absl::StatusOr<std::map<std::string, std::string>> tuned = TunedHyperparameters(agent, env_id);
  EXPECT_TRUE(tuned.ok()) << tuned.status();
  return Hyperparameters(tuned.ok() ? *tuned : std::map<std::string, std::string>());
}

class LearningTest : public testing::SharedServerTest {
 protected:
  // Trains `agent_name` with its tuned settings on `env_id` over the wire for seeds 0 to
  // `seeds - 1` (`options` with each seed), judges each kept policy on 100 fresh episodes, and
  // returns how many reach `threshold`; 0, with a failure, when a call fails.
  static int SeedsReaching(const std::string& agent_name, const std::string& env_id,
                           train::LoopOptions options, double threshold, uint64_t seeds);

  // Trains Q-learning on Taxi-v3 over the wire for seeds 0 to `seeds - 1` and returns how many
  // seeds' greedy policies are optimal from every one of the 300 start states.
  int TaxiSeedsOptimalFromEveryStart(uint64_t seeds);

  // Trains `agent_name` on the elevator as a residual agent on top of its PID, with
  // corrections of up to 5 N m (action_limit: the PID already tracks within millimetres), for
  // 21,000 steps (30 episodes), and compares the kept policy with the PID alone.
  static void ExpectElevatorAgentWithinTheMargin(const std::string& agent_name,
                                                 const std::string& env_id, Struct kwargs,
                                                 const Hyperparameters& hyperparameters);
};

// The first seed of the episodes on which trained policies are judged, and compared with the
// environments' PIDs (the training loop's own evaluations use 1,000,000 and 2,000,000 up).
constexpr uint64_t kTrackingSeed = 3'000'000;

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

// What an evaluation shows besides the return: the mean over every step of |error| and the
// largest |peak| seen, from functions of the step (a tracking error, an acceleration).
struct Tracking {
  double mean_return = 0.0;
  double mean_error = 0.0;
  double peak = 0.0;
};

using StepFigure = std::function<double(const StepResult&)>;

Tracking MeasureTracking(client::Env& env, Agent& agent, int episodes, const StepFigure& error,
                         const StepFigure& peak = nullptr) {
  double error_sum = 0.0;
  int64_t steps = 0;
  Tracking tracking;
  absl::StatusOr<train::Evaluation> evaluation =
      train::Evaluate(env, agent, episodes, kTrackingSeed, [&](int, const StepResult& step) {
        error_sum += std::abs(error(step));
        ++steps;
        if (peak) tracking.peak = std::max(tracking.peak, std::abs(peak(step)));
      });
  EXPECT_TRUE(evaluation.ok()) << evaluation.status();
  if (!evaluation.ok() || steps == 0) return tracking;
  tracking.mean_return = evaluation->mean_return;
  tracking.mean_error = error_sum / static_cast<double>(steps);
  return tracking;
}

TEST_F(LearningTest, ValueIterationOverTheWireGivesThe3x4Table) {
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

int LearningTest::TaxiSeedsOptimalFromEveryStart(uint64_t seeds) {
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie("Taxi-v3");
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie("Taxi-v3");
  if (!env || !eval_env) return 0;
  absl::StatusOr<TransitionModel> model = env->GetTransitionModel();
  EXPECT_TRUE(model.ok()) << model.status();
  if (!model.ok()) return 0;
  absl::StatusOr<PlanningResult> optimal = ValueIteration(*model, {.discount = 1.0});
  EXPECT_TRUE(optimal.ok()) << optimal.status();
  if (!optimal.ok()) return 0;
  const std::vector<int64_t> starts = TaxiStartStates();
  double optimal_mean = 0.0;
  for (int64_t s : starts) optimal_mean += optimal->values[s] / starts.size();
  EXPECT_NEAR(optimal_mean, 7.93, 0.005);

  // Optimal from every start within 580 to 740 episodes for seeds 0-4 in-process
  // (tests/unit/tabular_agents_test.cc); 2000 leaves room.
  constexpr int kEpisodes = 2000;
  int optimal_seeds = 0;
  for (uint64_t seed = 0; seed < seeds; ++seed) {
    Hyperparameters hyperparameters = Tuned("q_learning", "Taxi-v3");
    absl::StatusOr<std::unique_ptr<Agent>> agent = MakeAgent(
        "q_learning", env->observation_space(), env->action_space(), hyperparameters, seed);
    EXPECT_TRUE(agent.ok()) << agent.status();
    if (!agent.ok()) return 0;
    absl::StatusOr<train::TrainingResult> result = train::Train(
        *env, *eval_env, **agent, {.max_episodes = kEpisodes, .seed = seed, .eval_episodes = 10});
    EXPECT_TRUE(result.ok()) << result.status();
    if (!result.ok()) return 0;
    int suboptimal = 0;
    for (int64_t s : starts) {
      if (GreedyReturn(**agent, *model, s) < optimal->values[s] - 1e-9) ++suboptimal;
    }
    std::cout << "q_learning seed " << seed << ": suboptimal from " << suboptimal
              << " of 300 start states after " << kEpisodes << " episodes\n";
    if (suboptimal == 0) ++optimal_seeds;
  }
  return optimal_seeds;
}

TEST_F(LearningTest, QLearningOnTaxiBecomesOptimalFromEveryStartState) {
  EXPECT_EQ(TaxiSeedsOptimalFromEveryStart(1), 1);
}

TEST_F(LearningTest, QLearningOnTaxiBecomesOptimalFromEveryStartStateInFourOfFiveSeeds) {
  EXPECT_GE(TaxiSeedsOptimalFromEveryStart(5), 4);
}

TEST_F(LearningTest, SarsaOnTaxiReachesAGreedyMeanOf7Point5) {
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie("Taxi-v3");
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie("Taxi-v3");
  ASSERT_TRUE(env && eval_env);
  Hyperparameters hyperparameters = Tuned("sarsa", "Taxi-v3");
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent("sarsa", env->observation_space(), env->action_space(), hyperparameters, 0);
  ASSERT_TRUE(agent.ok()) << agent.status();
  absl::StatusOr<train::TrainingResult> result = train::Train(
      *env, *eval_env, **agent, {.max_episodes = 3000, .seed = 0, .eval_episodes = 100});
  ASSERT_TRUE(result.ok()) << result.status();
  std::cout << "sarsa: greedy mean " << result->final_evaluation.mean_return << " over 100\n";
  EXPECT_GE(result->final_evaluation.mean_return, 7.5);
}

int LearningTest::SeedsReaching(const std::string& agent_name, const std::string& env_id,
                                train::LoopOptions options, double threshold, uint64_t seeds) {
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie(env_id);
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie(env_id);
  if (!env || !eval_env) return 0;
  int successes = 0;
  for (uint64_t seed = 0; seed < seeds; ++seed) {
    Hyperparameters hyperparameters = Tuned(agent_name, env_id);
    absl::StatusOr<std::unique_ptr<Agent>> agent =
        MakeAgent(agent_name, env->observation_space(), env->action_space(), hyperparameters, seed);
    EXPECT_TRUE(agent.ok()) << agent.status();
    if (!agent.ok()) return 0;
    options.seed = seed;
    absl::StatusOr<train::TrainingResult> result = train::Train(*env, *eval_env, **agent, options);
    EXPECT_TRUE(result.ok()) << result.status();
    if (!result.ok()) return 0;
    absl::StatusOr<train::Evaluation> judged =
        train::Evaluate(*eval_env, **agent, 100, kTrackingSeed);
    EXPECT_TRUE(judged.ok()) << judged.status();
    if (!judged.ok()) return 0;
    std::cout << agent_name << " seed " << seed << ": best evaluation "
              << result->best_eval_mean_return << " at step " << result->best_eval_step
              << "; 100 fresh episodes " << judged->mean_return << "\n";
    if (judged->mean_return >= threshold) ++successes;
  }
  return successes;
}

// 100,000 steps, twice the 50,000 that Stable-Baselines3's DQN with rl-zoo's settings trains
// CartPole-v1 for; training stops once 10 evaluation episodes all last the full 500 steps.
train::LoopOptions CartPoleBudget() {
  return {.max_steps = 100000,
          .eval_every_steps = 2500,
          .eval_episodes = 10,
          .stop_at_eval_return = 500.0};
}

TEST_F(LearningTest, DqnOverTheWireBalancesCartPole) {
  EXPECT_EQ(SeedsReaching("dqn", "CartPole-v1", CartPoleBudget(), 475, 1), 1);
}

TEST_F(LearningTest, DqnOverTheWireBalancesCartPoleInFourOfFiveSeeds) {
  EXPECT_GE(SeedsReaching("dqn", "CartPole-v1", CartPoleBudget(), 475, 5), 4);
}

TEST_F(LearningTest, DqnCollectingFromEightCopiesBalancesCartPole) {
  absl::StatusOr<std::unique_ptr<client::RemoteVectorEnv>> envs = client::RemoteVectorEnv::Make(
      *channel_, "CartPole-v1", 8, {}, {.autoreset_mode = AutoresetMode::kSameStep});
  ASSERT_TRUE(envs.ok()) << envs.status();
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie("CartPole-v1");
  ASSERT_NE(eval_env, nullptr);
  Hyperparameters hyperparameters = Tuned("dqn", "CartPole-v1");
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent("dqn", eval_env->observation_space(), eval_env->action_space(), hyperparameters, 0);
  ASSERT_TRUE(agent.ok()) << agent.status();
  absl::StatusOr<train::TrainingResult> result = train::TrainVector(**envs, *eval_env, **agent,
                                                                    {.max_steps = 100000,
                                                                     .seed = 0,
                                                                     .eval_every_steps = 2500,
                                                                     .eval_episodes = 10,
                                                                     .stop_at_eval_return = 500.0});
  ASSERT_TRUE(result.ok()) << result.status();
  absl::StatusOr<train::Evaluation> judged =
      train::Evaluate(*eval_env, **agent, 100, kTrackingSeed);
  ASSERT_TRUE(judged.ok()) << judged.status();
  std::cout << "dqn on 8 copies: best evaluation " << result->best_eval_mean_return << " at step "
            << result->best_eval_step << "; 100 fresh episodes " << judged->mean_return << "\n";
  EXPECT_GE(judged->mean_return, 475);
}

// 20,000 steps, the budget of RLtools' own TD3 Pendulum-v1 example; an evaluation at -150 or
// better ends training early.
train::LoopOptions DdpgPendulumBudget() {
  return {.max_steps = 20000,
          .eval_every_steps = 2000,
          .eval_episodes = 10,
          .stop_at_eval_return = -150.0};
}

TEST_F(LearningTest, DdpgOverTheWireSwingsThePendulumUp) {
  EXPECT_EQ(SeedsReaching("ddpg", "Pendulum-v1", DdpgPendulumBudget(), -200, 1), 1);
}

TEST_F(LearningTest, DdpgOverTheWireSwingsThePendulumUpInFourOfFiveSeeds) {
  EXPECT_GE(SeedsReaching("ddpg", "Pendulum-v1", DdpgPendulumBudget(), -200, 5), 4);
}

TEST_F(LearningTest, ResidualDdpgBeatsThePidOnThePendulumCart) {
  const Struct residual = {{"mode", "residual"}};
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie("PendulumCart-v0", residual);
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie("PendulumCart-v0", residual);
  std::unique_ptr<client::RemoteEnv> pid_env = MakeOrDie("PendulumCart-v0", {{"mode", "pid"}});
  ASSERT_TRUE(env && eval_env && pid_env);
  Hyperparameters hyperparameters = Tuned("ddpg", "PendulumCart-v0");
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent("ddpg", env->observation_space(), env->action_space(), hyperparameters, 0);
  ASSERT_TRUE(agent.ok()) << agent.status();
  absl::StatusOr<train::TrainingResult> result =
      train::Train(*env, *eval_env, **agent,
                   {.max_steps = 30000, .seed = 0, .eval_every_steps = 3000, .eval_episodes = 5});
  ASSERT_TRUE(result.ok()) << result.status();

  // The kept policy on top of the PID, and the PID alone (it ignores the action), on the same
  // ten fresh episodes; observation 2 is the cart's distance to the target.
  auto distance = [](const StepResult& step) { return step.observation.AsDouble(2); };
  const Tracking learned = MeasureTracking(*eval_env, **agent, 10, distance);
  const Tracking pid = MeasureTracking(*pid_env, **agent, 10, distance);
  std::cout << "residual ddpg: return " << learned.mean_return << ", mean distance "
            << learned.mean_error << " m; pid alone: return " << pid.mean_return
            << ", mean distance " << pid.mean_error << " m\n";
  EXPECT_GT(learned.mean_return, pid.mean_return);
  EXPECT_LT(learned.mean_error, pid.mean_error);
}

// The elevator's figures: |position - setpoint| (observations 1 and 0), and the acceleration
// over the last control period (observation 3), on every step.
double ElevatorError(const StepResult& step) {
  return step.observation.AsDouble(1) - step.observation.AsDouble(0);
}
double ElevatorAcceleration(const StepResult& step) { return step.observation.AsDouble(3); }

void LearningTest::ExpectElevatorAgentWithinTheMargin(const std::string& agent_name,
                                                      const std::string& env_id, Struct kwargs,
                                                      const Hyperparameters& hyperparameters) {
  kwargs["mode"] = "residual";
  kwargs["action_limit"] = 5.0;
  std::unique_ptr<client::RemoteEnv> env = MakeOrDie(env_id, kwargs);
  std::unique_ptr<client::RemoteEnv> eval_env = MakeOrDie(env_id, kwargs);
  // The same spaces, so that the agent's (ignored) actions are valid there too.
  Struct pid_kwargs = kwargs;
  pid_kwargs["mode"] = "pid";
  std::unique_ptr<client::RemoteEnv> pid_env = MakeOrDie(env_id, pid_kwargs);
  ASSERT_TRUE(env && eval_env && pid_env);
  Hyperparameters copy = hyperparameters;
  absl::StatusOr<std::unique_ptr<Agent>> agent =
      MakeAgent(agent_name, env->observation_space(), env->action_space(), copy, 0);
  ASSERT_TRUE(agent.ok()) << agent.status();
  absl::StatusOr<train::TrainingResult> result =
      train::Train(*env, *eval_env, **agent,
                   {.max_steps = 21000, .seed = 0, .eval_every_steps = 2100, .eval_episodes = 5});
  ASSERT_TRUE(result.ok()) << result.status();

  const Tracking learned =
      MeasureTracking(*eval_env, **agent, 10, ElevatorError, ElevatorAcceleration);
  const Tracking pid = MeasureTracking(*pid_env, **agent, 10, ElevatorError, ElevatorAcceleration);
  std::cout << agent_name << " on " << env_id << ": mean |position - setpoint| "
            << learned.mean_error * 1000 << " mm, peak acceleration " << learned.peak
            << " m/s^2; pid alone: " << pid.mean_error * 1000 << " mm, " << pid.peak
            << " m/s^2 (ratio " << learned.mean_error / pid.mean_error << ")\n";
  EXPECT_LE(learned.mean_error, 1.2 * pid.mean_error);
  // A ride inside 1.5 m/s^2 (the acceleration above which *Reinforcement Learning for Control of
  // Mechatronic Systems*, section 3.2.3, penalised a ride is 1 m/s^2), which DDPG must keep and DQN
  // keeps too.
  EXPECT_LE(learned.peak, 1.5);
}

TEST_F(LearningTest, ResidualDqnOnTheElevatorTracksWithinTwentyPercentOfThePid) {
  ExpectElevatorAgentWithinTheMargin("dqn", "ElevatorDiscrete-v0", {{"torque_step", 1.0}},
                                     Tuned("dqn", "ElevatorDiscrete-v0"));
}

TEST_F(LearningTest, ResidualDdpgOnTheElevatorTracksWithinTwentyPercentOfThePid) {
  ExpectElevatorAgentWithinTheMargin("ddpg", "Elevator-v0", {}, Tuned("ddpg", "Elevator-v0"));
}

// SeedsReaching's counterpart for `copies` copies of `env_id` at once (train::TrainVector, with
// same-step autoreset): the same budget of environment steps in a `copies`-th of the round
// trips, which the continuous-control agents' tests need to stay short.
int SeedsReachingOnCopies(const std::shared_ptr<grpc::Channel>& channel, client::Env& eval_env,
                          const std::string& agent_name, const std::string& env_id, int copies,
                          train::LoopOptions options, double threshold, uint64_t seeds) {
  absl::StatusOr<std::unique_ptr<client::RemoteVectorEnv>> envs = client::RemoteVectorEnv::Make(
      channel, env_id, copies, {}, {.autoreset_mode = AutoresetMode::kSameStep});
  EXPECT_TRUE(envs.ok()) << envs.status();
  if (!envs.ok()) return 0;
  int successes = 0;
  for (uint64_t seed = 0; seed < seeds; ++seed) {
    Hyperparameters hyperparameters = Tuned(agent_name, env_id);
    absl::StatusOr<std::unique_ptr<Agent>> agent = MakeAgent(
        agent_name, eval_env.observation_space(), eval_env.action_space(), hyperparameters, seed);
    EXPECT_TRUE(agent.ok()) << agent.status();
    if (!agent.ok()) return 0;
    options.seed = seed;
    absl::StatusOr<train::TrainingResult> result =
        train::TrainVector(**envs, eval_env, **agent, options);
    EXPECT_TRUE(result.ok()) << result.status();
    if (!result.ok()) return 0;
    absl::StatusOr<train::Evaluation> judged =
        train::Evaluate(eval_env, **agent, 100, kTrackingSeed);
    EXPECT_TRUE(judged.ok()) << judged.status();
    if (!judged.ok()) return 0;
    std::cout << agent_name << " on " << copies << " copies, seed " << seed << ": best evaluation "
              << result->best_eval_mean_return << " at step " << result->best_eval_step
              << "; 100 fresh episodes " << judged->mean_return << "\n";
    if (judged->mean_return >= threshold) ++successes;
  }
  return successes;
}

// The budget of TD3's and SAC's Pendulum tests: 20,000 steps, as DDPG's (RLtools' TD3 averages
// -140 there), collected from 4 copies; an evaluation of -146 or better over its 10 episodes
// ends training early. The kept policy must reach -150 over 100 fresh episodes.
train::LoopOptions PendulumBudget() {
  return {.max_steps = 20000,
          .eval_every_steps = 2000,
          .eval_episodes = 10,
          .stop_at_eval_return = -146.0};
}

// Trains `agent_name` on 4 copies of Pendulum-v1 for seeds 0 to `seeds - 1` with
// PendulumBudget() and returns how many reach -150.
int PendulumSeedsOnCopies(const std::shared_ptr<grpc::Channel>& channel,
                          std::unique_ptr<client::RemoteEnv> eval_env,
                          const std::string& agent_name, uint64_t seeds) {
  EXPECT_NE(eval_env, nullptr);
  if (eval_env == nullptr) return 0;
  return SeedsReachingOnCopies(channel, *eval_env, agent_name, "Pendulum-v1", 4, PendulumBudget(),
                               -150, seeds);
}

TEST_F(LearningTest, Td3OverTheWireSwingsThePendulumUpToMinus150) {
  EXPECT_EQ(PendulumSeedsOnCopies(*channel_, MakeOrDie("Pendulum-v1"), "td3", 1), 1);
}

TEST_F(LearningTest, Td3OverTheWireSwingsThePendulumUpToMinus150InFourOfFiveSeeds) {
  EXPECT_GE(PendulumSeedsOnCopies(*channel_, MakeOrDie("Pendulum-v1"), "td3", 5), 4);
}

TEST_F(LearningTest, SacOverTheWireSwingsThePendulumUpToMinus150) {
  EXPECT_EQ(PendulumSeedsOnCopies(*channel_, MakeOrDie("Pendulum-v1"), "sac", 1), 1);
}

TEST_F(LearningTest, SacOverTheWireSwingsThePendulumUpToMinus150InFourOfFiveSeeds) {
  EXPECT_GE(PendulumSeedsOnCopies(*channel_, MakeOrDie("Pendulum-v1"), "sac", 5), 4);
}

}  // namespace
}  // namespace gymrpc::agents
