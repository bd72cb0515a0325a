// Q-learning and SARSA: updates checked by hand, SARSA's on-policy action, schedules, save and
// load, determinism, and learning Taxi-v3 in-process.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "client_cpp/env.h"
#include "common/gym_types.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/planning.h"
#include "rl/agents/q_learning.h"
#include "rl/agents/sarsa.h"
#include "tests/unit/test_envs.h"

namespace gymrpc::agents {
namespace {

using Values = std::map<std::string, std::string>;

using testing::ChainEnv;
using testing::InProcessEnv;

std::unique_ptr<InProcessEnv> MakeTaxi() { return testing::MakeInProcessEnv("Taxi-v3"); }

// One episode: training (explore, Observe, EndEpisode) or greedy evaluation. The return.
double RunEpisode(client::Env& env, Agent& agent, bool train, std::optional<uint64_t> seed) {
  absl::StatusOr<ResetResult> reset = env.Reset(seed, {});
  EXPECT_TRUE(reset.ok()) << reset.status();
  Tensor observation = reset->observation;
  double total = 0.0;
  while (true) {
    const Tensor action = agent.Act(observation, /*explore=*/train);
    absl::StatusOr<StepResult> step = env.Step(action);
    EXPECT_TRUE(step.ok()) << step.status();
    if (!step.ok()) break;
    total += step->reward;
    if (train) {
      agent.Observe({observation, action, step->reward, step->observation, step->terminated,
                     step->truncated});
    }
    observation = step->observation;
    if (step->terminated || step->truncated) break;
  }
  if (train) agent.EndEpisode();
  return total;
}

template <typename AgentType>
std::unique_ptr<AgentType> MakeAgent(const Space& observation_space, const Space& action_space,
                                     const Values& values, uint64_t seed = 0) {
  Hyperparameters h(values);
  absl::StatusOr<std::unique_ptr<AgentType>> agent =
      AgentType::Make(observation_space, action_space, h, seed);
  if (!agent.ok()) {
    std::fprintf(stderr, "Make failed: %s\n", agent.status().ToString().c_str());
    std::abort();
  }
  return *std::move(agent);
}

Experience Step(int64_t s, int64_t a, double r, int64_t next, bool terminated = false,
                bool truncated = false) {
  return {Tensor::Scalar(s), Tensor::Scalar(a), r, Tensor::Scalar(next), terminated, truncated};
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("gymrpc_tabular_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

const Values kHandValues = {{"learning_rate", "0.5"}, {"discount", "0.9"}};

TEST(QLearningTest, UpdateMatchesAHandComputedStep) {
  auto agent = MakeAgent<QLearningAgent>(Space::Discrete(3), Space::Discrete(2), kHandValues);
  agent->mutable_table()(1, 0) = 2.0;
  agent->mutable_table()(1, 1) = 4.0;
  // Q(0, 1) = 0 + 0.5 * (1 + 0.9 * max(2, 4) - 0) = 2.3.
  agent->Observe(Step(0, 1, 1.0, 1));
  EXPECT_DOUBLE_EQ(agent->table()(0, 1), 2.3);
  // Again: 2.3 + 0.5 * (1 + 3.6 - 2.3) = 3.45.
  agent->Observe(Step(0, 1, 1.0, 1));
  EXPECT_DOUBLE_EQ(agent->table()(0, 1), 3.45);
  EXPECT_EQ(agent->table()(0, 0), 0.0);
}

TEST(QLearningTest, StopsAtTerminationAndBootstrapsThroughTruncation) {
  auto terminated = MakeAgent<QLearningAgent>(Space::Discrete(3), Space::Discrete(2), kHandValues);
  terminated->mutable_table()(1, 1) = 4.0;
  terminated->Observe(Step(0, 0, 1.0, 1, /*terminated=*/true));
  EXPECT_DOUBLE_EQ(terminated->table()(0, 0), 0.5);

  auto truncated = MakeAgent<QLearningAgent>(Space::Discrete(3), Space::Discrete(2), kHandValues);
  truncated->mutable_table()(1, 1) = 4.0;
  truncated->Observe(Step(0, 0, 1.0, 1, /*terminated=*/false, /*truncated=*/true));
  EXPECT_DOUBLE_EQ(truncated->table()(0, 0), 0.5 * (1.0 + 0.9 * 4.0));
}

TEST(QLearningTest, SchedulesAdvancePerEpisodeAndShowInMetrics) {
  auto agent = MakeAgent<QLearningAgent>(Space::Discrete(2), Space::Discrete(2),
                                         {{"learning_rate", "0.5"},
                                          {"learning_rate_decay", "0.1"},
                                          {"learning_rate_min", "0.01"},
                                          {"epsilon_schedule", "linear"},
                                          {"epsilon_decay_episodes", "4"},
                                          {"epsilon_min", "0.2"}});
  EXPECT_EQ(agent->Metrics(),
            (std::map<std::string, double>{{"epsilon", 1.0}, {"learning_rate", 0.5}}));
  for (int i = 0; i < 10; ++i) agent->EndEpisode();
  EXPECT_EQ(agent->episodes(), 10);
  const std::map<std::string, double> metrics = agent->Metrics();
  EXPECT_DOUBLE_EQ(metrics.at("learning_rate"), 0.5 * std::exp(-1.0));
  EXPECT_DOUBLE_EQ(metrics.at("epsilon"), 0.2);
  // The update uses the decayed rate: Q = 0.5 e^-1 * 1.
  agent->Observe(Step(0, 0, 1.0, 1, /*terminated=*/true));
  EXPECT_DOUBLE_EQ(agent->table()(0, 0), 0.5 * std::exp(-1.0));

  auto softmax = MakeAgent<SarsaAgent>(Space::Discrete(2), Space::Discrete(2),
                                       {{"exploration", "softmax"}, {"temperature", "2"}});
  EXPECT_EQ(softmax->Metrics(),
            (std::map<std::string, double>{{"temperature", 2.0}, {"learning_rate", 0.1}}));
}

// With learning_rate_unit=visits the step size follows each pair's own update count, not the
// episodes: 1 / (1 + n(s, a)) makes Q(s, a) the average of its targets.
template <typename AgentType>
void ExpectStepSizesCountVisitsOfEachPair() {
  const Values per_visit = {{"learning_rate", "1"},
                            {"learning_rate_unit", "visits"},
                            {"learning_rate_schedule", "polynomial"},
                            {"learning_rate_decay", "1"}};
  auto agent = MakeAgent<AgentType>(Space::Discrete(3), Space::Discrete(2), per_visit);
  EXPECT_EQ(agent->Metrics().at("learning_rate"), 1.0);
  for (double reward : {1.0, 2.0, 3.0, 6.0}) {
    agent->Observe(Step(0, 0, reward, 1, /*terminated=*/true));
  }
  EXPECT_DOUBLE_EQ(agent->table()(0, 0), 3.0);  // (1 + 2 + 3 + 6) / 4.
  EXPECT_EQ(agent->visits(0, 0), 4);
  // Another pair starts at step size 1.
  agent->Observe(Step(1, 1, 5.0, 2, /*terminated=*/true));
  EXPECT_EQ(agent->table()(1, 1), 5.0);
  EXPECT_EQ(agent->visits(1, 1), 1);
  EXPECT_EQ(agent->visits(1, 0), 0);
  // The metric: the mean step size of the episode's updates, 1, 1/2, 1/3, 1/4 and 1.
  agent->EndEpisode();
  EXPECT_DOUBLE_EQ(agent->Metrics().at("learning_rate"), (1.0 + 0.5 + 1.0 / 3 + 0.25 + 1.0) / 5);
  // Episodes without updates change neither the metric nor the step sizes.
  for (int i = 0; i < 100; ++i) agent->EndEpisode();
  EXPECT_DOUBLE_EQ(agent->Metrics().at("learning_rate"), (1.0 + 0.5 + 1.0 / 3 + 0.25 + 1.0) / 5);
  agent->Observe(Step(0, 0, 8.0, 1, /*terminated=*/true));
  EXPECT_DOUBLE_EQ(agent->table()(0, 0), 4.0);  // 3 + (8 - 3) / 5.

  // A file holds no counts: a loaded agent counts from 0 again.
  const std::string path = TempPath("per_visit");
  ASSERT_TRUE(agent->Save(path).ok());
  auto loaded = MakeAgent<AgentType>(Space::Discrete(3), Space::Discrete(2), per_visit);
  ASSERT_TRUE(loaded->Load(path).ok());
  std::filesystem::remove(path);
  EXPECT_EQ(loaded->table(), agent->table());
  EXPECT_EQ(loaded->visits(0, 0), 0);
  loaded->Observe(Step(0, 0, 10.0, 1, /*terminated=*/true));
  EXPECT_EQ(loaded->table()(0, 0), 10.0);

  // A linear schedule over visits reads learning_rate_decay_visits.
  auto linear = MakeAgent<AgentType>(Space::Discrete(3), Space::Discrete(2),
                                     {{"learning_rate", "1"},
                                      {"learning_rate_min", "0.5"},
                                      {"learning_rate_unit", "visits"},
                                      {"learning_rate_schedule", "linear"},
                                      {"learning_rate_decay_visits", "2"}});
  for (int i = 0; i < 4; ++i) linear->Observe(Step(2, 0, 8.0, 0, /*terminated=*/true));
  EXPECT_EQ(linear->table()(2, 0), 8.0);  // Step sizes 1, 0.75, 0.5, 0.5 toward 8.
  linear->EndEpisode();
  EXPECT_DOUBLE_EQ(linear->Metrics().at("learning_rate"), (1.0 + 0.75 + 0.5 + 0.5) / 4);

  // Counting episodes (the default), nothing is counted.
  auto per_episode = MakeAgent<AgentType>(Space::Discrete(3), Space::Discrete(2), kHandValues);
  per_episode->Observe(Step(0, 0, 1.0, 1, /*terminated=*/true));
  EXPECT_EQ(per_episode->visits(0, 0), 0);
}

TEST(TabularAgentsTest, StepSizesCanCountVisitsOfEachPair) {
  ExpectStepSizesCountVisitsOfEachPair<QLearningAgent>();
  ExpectStepSizesCountVisitsOfEachPair<SarsaAgent>();
}

// Sets Q(1, .) = {10, 0}, explores uniformly (epsilon 1), and learns from 0 --a=0, r=0--> 1
// 400 times, each time checking the update against the action the agent then takes in state 1.
// Returns how many updates used Q(1, taken action); the taken actions are counted in `taken`.
template <typename AgentType>
int UpdatesThatUsedTheTakenAction(std::vector<int>& taken) {
  auto agent = MakeAgent<AgentType>(Space::Discrete(2), Space::Discrete(2),
                                    {{"learning_rate", "0.5"},
                                     {"discount", "0.9"},
                                     {"epsilon", "1"},
                                     {"epsilon_schedule", "constant"}},
                                    /*seed=*/3);
  taken.assign(2, 0);
  int matches = 0;
  for (int trial = 0; trial < 400; ++trial) {
    agent->mutable_table()(0, 0) = 0.0;
    agent->mutable_table()(1, 0) = 10.0;
    agent->mutable_table()(1, 1) = 0.0;
    agent->Observe(Step(0, 0, 0.0, 1));
    const int64_t next_action = agent->Act(Tensor::Scalar(1), /*explore=*/true).AsInt64(0);
    ++taken[static_cast<size_t>(next_action)];
    const double expected = 0.5 * 0.9 * agent->table()(1, next_action);
    if (agent->table()(0, 0) == expected) ++matches;
    agent->EndEpisode();
  }
  return matches;
}

TEST(SarsaTest, UpdatesWithTheActionItThenTakes) {
  std::vector<int> taken;
  EXPECT_EQ(UpdatesThatUsedTheTakenAction<SarsaAgent>(taken), 400);
  // Both next actions happened, so a max-based update would have been caught.
  EXPECT_GT(taken[0], 150);
  EXPECT_GT(taken[1], 150);
  // The same check fails for Q-learning, which bootstraps from max Q(1, .) = 10.
  std::vector<int> q_taken;
  const int q_matches = UpdatesThatUsedTheTakenAction<QLearningAgent>(q_taken);
  EXPECT_EQ(q_matches, q_taken[0]);
  EXPECT_LT(q_matches, 400);
}

// In state 0 with Q(0, .) = {1, 0} and greedy exploration (epsilon 0), a step 0 --a=0,
// r=-10--> 0 makes action 1 the greedy one. SARSA drew a' = 0 before the update, learned from
// it and must take it next; a fresh draw would give 1.
std::unique_ptr<SarsaAgent> SarsaAfterSelfLoop(bool truncated) {
  auto agent = MakeAgent<SarsaAgent>(Space::Discrete(2), Space::Discrete(2),
                                     {{"learning_rate", "0.5"},
                                      {"discount", "0.9"},
                                      {"epsilon", "0"},
                                      {"epsilon_min", "0"},
                                      {"epsilon_schedule", "constant"}});
  agent->mutable_table()(0, 0) = 1.0;
  agent->Observe(Step(0, 0, -10.0, 0, /*terminated=*/false, truncated));
  // Q(0, 0) = 1 + 0.5 * (-10 + 0.9 * Q(0, a' = 0) - 1) = -4.05.
  EXPECT_DOUBLE_EQ(agent->table()(0, 0), -4.05);
  return agent;
}

TEST(SarsaTest, TakesTheKeptActionOnceAndOnlyWithinTheEpisode) {
  auto agent = SarsaAfterSelfLoop(/*truncated=*/false);
  // Greedy evaluation neither uses nor drops the kept action.
  EXPECT_EQ(agent->Act(Tensor::Scalar(0), /*explore=*/false).AsInt64(0), 1);
  EXPECT_EQ(agent->Act(Tensor::Scalar(0), /*explore=*/true).AsInt64(0), 0);
  EXPECT_EQ(agent->Act(Tensor::Scalar(0), /*explore=*/true).AsInt64(0), 1);  // Used up.

  auto ended = SarsaAfterSelfLoop(/*truncated=*/false);
  ended->EndEpisode();
  EXPECT_EQ(ended->Act(Tensor::Scalar(0), /*explore=*/true).AsInt64(0), 1);

  auto cut = SarsaAfterSelfLoop(/*truncated=*/true);
  EXPECT_EQ(cut->Act(Tensor::Scalar(0), /*explore=*/true).AsInt64(0), 1);
}

TEST(SarsaTest, StopsAtTermination) {
  auto agent = MakeAgent<SarsaAgent>(Space::Discrete(3), Space::Discrete(2), kHandValues);
  agent->mutable_table()(1, 0) = 4.0;
  agent->mutable_table()(1, 1) = 4.0;
  agent->Observe(Step(0, 1, 1.0, 1, /*terminated=*/true));
  EXPECT_DOUBLE_EQ(agent->table()(0, 1), 0.5);
}

template <typename AgentType>
void ExpectLearnsTheChain(const Values& values) {
  ChainEnv env(6, 30);
  auto agent = MakeAgent<AgentType>(env.observation_space(), env.action_space(), values, 1);
  for (int episode = 0; episode < 300; ++episode) RunEpisode(env, *agent, true, std::nullopt);
  for (int64_t s = 0; s < 5; ++s) {
    EXPECT_EQ(agent->Act(Tensor::Scalar(s), /*explore=*/false).AsInt64(0), 1) << "state " << s;
  }
  EXPECT_EQ(RunEpisode(env, *agent, false, std::nullopt), 1.0);
}

TEST(TabularAgentsTest, LearnTheChain) {
  ExpectLearnsTheChain<QLearningAgent>({{"learning_rate", "0.5"}, {"discount", "0.9"}});
  ExpectLearnsTheChain<SarsaAgent>({{"learning_rate", "0.5"}, {"discount", "0.9"}});
  ExpectLearnsTheChain<QLearningAgent>(
      {{"exploration", "softmax"}, {"temperature", "0.5"}, {"temperature_decay", "0.02"}});
}

template <typename AgentType>
std::unique_ptr<AgentType> TrainedOnChain(uint64_t seed, int episodes = 50) {
  ChainEnv env(8, 20);
  auto agent = MakeAgent<AgentType>(env.observation_space(), env.action_space(),
                                    {{"learning_rate", "0.3"}}, seed);
  for (int episode = 0; episode < episodes; ++episode) {
    RunEpisode(env, *agent, true, std::nullopt);
  }
  return agent;
}

TEST(TabularAgentsTest, DeterministicForASeed) {
  EXPECT_EQ(TrainedOnChain<QLearningAgent>(5)->table(), TrainedOnChain<QLearningAgent>(5)->table());
  EXPECT_EQ(TrainedOnChain<SarsaAgent>(5)->table(), TrainedOnChain<SarsaAgent>(5)->table());
  EXPECT_NE(TrainedOnChain<QLearningAgent>(5)->table(), TrainedOnChain<QLearningAgent>(6)->table());
}

TEST(TabularAgentsTest, GreedyEvaluationDoesNotChangeTraining) {
  ChainEnv env(8, 20);
  auto plain = MakeAgent<QLearningAgent>(env.observation_space(), env.action_space(), {}, 9);
  auto evaluated = MakeAgent<QLearningAgent>(env.observation_space(), env.action_space(), {}, 9);
  for (int episode = 0; episode < 40; ++episode) {
    RunEpisode(env, *plain, true, std::nullopt);
    RunEpisode(env, *evaluated, true, std::nullopt);
    RunEpisode(env, *evaluated, false, std::nullopt);
  }
  EXPECT_EQ(plain->table(), evaluated->table());
}

TEST(TabularAgentsTest, MakeReportsBadHyperparameters) {
  auto expect_error = [](const Values& values, const std::string& needle,
                         const Space& observation_space = Space::Discrete(4)) {
    Hyperparameters h(values);
    absl::StatusOr<std::unique_ptr<QLearningAgent>> agent =
        QLearningAgent::Make(observation_space, Space::Discrete(2), h, 0);
    ASSERT_FALSE(agent.ok()) << needle;
    EXPECT_EQ(agent.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_TRUE(absl::StrContains(agent.status().message(), needle)) << agent.status();
  };
  expect_error({{"learnig_rate", "0.1"}}, "unknown hyperparameter --learnig_rate");
  expect_error({{"learning_rate", "2"}}, "--learning_rate=2");
  expect_error({{"discount", "abc"}}, "--discount=abc");
  expect_error({{"epsilon", "0.01"}}, "--epsilon_min=0.05 is above --epsilon=0.01");
  expect_error({{"observation_bins", "4"}}, "unknown hyperparameter --observation_bins");
  expect_error({{"learning_rate_unit", "steps"}}, "--learning_rate_unit=steps");
  expect_error({{"learning_rate_unit", "visits"}, {"learning_rate_decay_episodes", "10"}},
               "unknown hyperparameter --learning_rate_decay_episodes");
  expect_error({{"observation_bins", "100"}}, "use fewer observation_bins",
               Space::Box(-1.0, 1.0, {6}));
  // A constant schedule ignores the floor.
  Hyperparameters greedy(Values{{"epsilon", "0"}, {"epsilon_schedule", "constant"}});
  EXPECT_TRUE(QLearningAgent::Make(Space::Discrete(4), Space::Discrete(2), greedy, 0).ok());
}

TEST(TabularAgentsTest, DiscretizedBoxSpacesActInsideTheActionSpace) {
  const Space observation = Space::Box({-1.0, 0.0}, {1.0, 4.0}, {2});
  const Space action = Space::Box(-50.0, 50.0, {1});
  auto agent = MakeAgent<QLearningAgent>(
      observation, action,
      {{"observation_bins", "2,4"}, {"action_levels", "5"}, {"learning_rate", "1"}});
  EXPECT_EQ(agent->table().num_states(), 8);
  EXPECT_EQ(agent->table().num_actions(), 5);
  const Tensor x = Tensor::Vector(std::vector<float>{0.5f, 3.5f});  // Bins 1 and 3: state 7.
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(action.Contains(agent->Act(x, true)));
  agent->Observe({x, Tensor::Vector(std::vector<float>{25.0f}), 2.0, x, true, false});
  EXPECT_EQ(agent->table()(7, 3), 2.0);
  EXPECT_EQ(agent->Act(x, false), Tensor::Vector(std::vector<float>{25.0f}));
}

template <typename AgentType>
void ExpectSaveLoadRoundTrip() {
  const std::string path = TempPath("round_trip");
  auto trained = TrainedOnChain<AgentType>(2);
  ASSERT_TRUE(trained->Save(path).ok());
  auto loaded =
      MakeAgent<AgentType>(Space::Discrete(8), Space::Discrete(2), {{"learning_rate", "0.3"}}, 2);
  ASSERT_TRUE(loaded->Load(path).ok()) << loaded->Load(path);
  EXPECT_EQ(loaded->table(), trained->table());
  EXPECT_EQ(loaded->episodes(), 50);
  EXPECT_EQ(loaded->Metrics(), trained->Metrics());
  for (int64_t s = 0; s < 8; ++s) {
    EXPECT_EQ(loaded->Act(Tensor::Scalar(s), false), trained->Act(Tensor::Scalar(s), false));
  }
  std::filesystem::remove(path);
}

TEST(TabularAgentsTest, SaveAndLoadRoundTrip) {
  ExpectSaveLoadRoundTrip<QLearningAgent>();
  ExpectSaveLoadRoundTrip<SarsaAgent>();
}

TEST(TabularAgentsTest, LoadTakesTheFilesDiscretizerSettings) {
  const std::string path = TempPath("box");
  const Space observation = Space::Box(-1.0, 1.0, {2});
  const Space action = Space::Box(-2.0, 2.0, {1});
  auto saved = MakeAgent<SarsaAgent>(observation, action,
                                     {{"observation_bins", "3"}, {"action_levels", "3"}});
  saved->mutable_table()(4, 2) = 7.5;
  ASSERT_TRUE(saved->Save(path).ok());
  auto loaded = MakeAgent<SarsaAgent>(observation, action, {});  // 10 bins, 5 levels.
  ASSERT_EQ(loaded->table().num_states(), 100);
  ASSERT_TRUE(loaded->Load(path).ok()) << loaded->Load(path);
  EXPECT_EQ(loaded->table().num_states(), 9);
  EXPECT_EQ(loaded->table().num_actions(), 3);
  EXPECT_EQ(loaded->discretizer().settings().observation_bins, (std::vector<int64_t>{3, 3}));
  EXPECT_EQ(loaded->Act(Tensor::Vector(std::vector<float>{0.0f, 0.0f}), false),
            Tensor::Vector(std::vector<float>{2.0f}));
  std::filesystem::remove(path);
}

std::string ReadAll(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

void WriteAll(const std::string& path, const std::string& contents) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << contents;
}

TEST(TabularAgentsTest, LoadErrorsNameTheProblemAndChangeNothing) {
  const std::string path = TempPath("errors");
  auto q = TrainedOnChain<QLearningAgent>(4);
  ASSERT_TRUE(q->Save(path).ok());
  const std::string good = ReadAll(path);

  auto fresh = MakeAgent<QLearningAgent>(Space::Discrete(8), Space::Discrete(2), {});
  const QTable before = fresh->table();
  auto expect_error = [&](Agent& agent, const std::string& contents, const std::string& needle) {
    WriteAll(path, contents);
    const absl::Status status = agent.Load(path);
    EXPECT_FALSE(status.ok()) << needle;
    EXPECT_TRUE(absl::StrContains(status.message(), needle)) << status;
  };
  auto sarsa = MakeAgent<SarsaAgent>(Space::Discrete(8), Space::Discrete(2), {});
  expect_error(*sarsa, good, "holds a 'q_learning' table, not 'sarsa'");
  auto other_space = MakeAgent<QLearningAgent>(Space::Discrete(9), Space::Discrete(2), {});
  expect_error(*other_space, good,
               "was saved for observation_space Discrete(8), but this agent's is Discrete(9)");
  expect_error(*fresh, good.substr(0, good.size() - 5), "truncated: 8 states x 2 actions need 128");
  expect_error(*fresh, good + "x", "too long");
  expect_error(*fresh, "hello\n", "not a Q-table file");
  expect_error(*fresh, good.substr(0, 40), "header");
  std::string resized = good;
  resized.replace(resized.find("states 8"), 8, "states 4");
  expect_error(*fresh, resized, "need 64 bytes of values, the file has 128");
  std::string huge = good;
  huge.replace(huge.find("states 8"), 8, "states 99999999999");
  expect_error(*fresh, huge, "is not allowed");
  EXPECT_EQ(fresh->table(), before);
  EXPECT_EQ(fresh->episodes(), 0);

  std::filesystem::remove(path);
  EXPECT_EQ(fresh->Load(path).code(), absl::StatusCode::kNotFound);
}

// Taxi-v3 in-process. The optimal undiscounted return from every starting state, by value
// iteration; their mean over the 300 starts is 7.93.
struct TaxiReference {
  std::vector<int64_t> starts;
  std::vector<double> optimal;
};

TaxiReference MakeTaxiReference(const TransitionModel& model) {
  absl::StatusOr<PlanningResult> plan = ValueIteration(model, {.discount = 1.0});
  EXPECT_TRUE(plan.ok()) << plan.status();
  TaxiReference reference;
  double total = 0.0;
  for (int64_t s = 0; s < 500; ++s) {
    const int64_t passenger = (s / 4) % 5;
    if (passenger == 4 || passenger == s % 4) continue;
    reference.starts.push_back(s);
    reference.optimal.push_back(plan->values[static_cast<size_t>(s)]);
    total += reference.optimal.back();
  }
  EXPECT_EQ(reference.starts.size(), 300u);
  EXPECT_NEAR(total / 300.0, 7.93, 1e-9);
  return reference;
}

// How many starting states the agent's greedy policy plays optimally (Taxi without rain is
// deterministic, so one rollout through the model per start).
int OptimalStarts(const TransitionModel& model, const TaxiReference& reference, Agent& agent) {
  int optimal = 0;
  for (size_t i = 0; i < reference.starts.size(); ++i) {
    int64_t state = reference.starts[i];
    double total = 0.0;
    for (int step = 0; step < 200; ++step) {
      const int64_t action = agent.Act(Tensor::Scalar(state), /*explore=*/false).AsInt64(0);
      const Transition& t = model.outcomes(state, action)[0];
      total += t.reward;
      state = t.next_state;
      if (t.terminated) break;
    }
    if (total == reference.optimal[i]) ++optimal;
  }
  return optimal;
}

TEST(TaxiLearningTest, QLearningBecomesOptimalFromEveryStartWithin5000Episodes) {
  // lr 0.5, gamma 0.95 as in the article *Model-free RL: an overview*; epsilon 1 -> 0.1 linearly
  // over the 5000 episodes.
  const Values values = {{"learning_rate", "0.5"},
                         {"discount", "0.95"},
                         {"epsilon_schedule", "linear"},
                         {"epsilon_decay_episodes", "5000"},
                         {"epsilon_min", "0.1"}};
  std::unique_ptr<InProcessEnv> env = MakeTaxi();
  const TaxiReference reference = MakeTaxiReference(env->model());
  for (uint64_t seed = 0; seed < 5; ++seed) {
    auto agent =
        MakeAgent<QLearningAgent>(env->observation_space(), env->action_space(), values, seed);
    int episodes = 0;
    int optimal = 0;
    while (episodes < 5000 && optimal < 300) {
      RunEpisode(*env, *agent, true, episodes == 0 ? std::optional<uint64_t>(seed) : std::nullopt);
      if (++episodes % 10 == 0) optimal = OptimalStarts(env->model(), reference, *agent);
    }
    EXPECT_EQ(optimal, 300) << "seed " << seed;
    std::printf("Q-learning seed %lu: optimal from all 300 starts after %d episodes\n",
                static_cast<unsigned long>(seed), episodes);
  }
}

TEST(TaxiLearningTest, SarsaReachesAGreedyMeanOf7Point5Within5000Episodes) {
  // lr 0.2, gamma 0.99, epsilon 1 -> 0.05 by the default exponential decay (0.01 per episode).
  const Values values = {{"learning_rate", "0.2"}, {"discount", "0.99"}};
  std::unique_ptr<InProcessEnv> env = MakeTaxi();
  std::unique_ptr<InProcessEnv> evaluation = MakeTaxi();
  for (uint64_t seed = 0; seed < 5; ++seed) {
    auto agent = MakeAgent<SarsaAgent>(env->observation_space(), env->action_space(), values, seed);
    int episodes = 0;
    double mean = -1e9;
    while (episodes < 5000 && mean < 7.5) {
      RunEpisode(*env, *agent, true, episodes == 0 ? std::optional<uint64_t>(seed) : std::nullopt);
      if (++episodes % 50 == 0) {
        double total = 0.0;
        for (uint64_t e = 0; e < 100; ++e)
          total += RunEpisode(*evaluation, *agent, false, 10'000 + e);
        mean = total / 100.0;
      }
    }
    EXPECT_GE(mean, 7.5) << "seed " << seed;
    std::printf("SARSA seed %lu: greedy 100-episode mean %.2f after %d episodes\n",
                static_cast<unsigned long>(seed), mean, episodes);
  }
}

}  // namespace
}  // namespace gymrpc::agents
