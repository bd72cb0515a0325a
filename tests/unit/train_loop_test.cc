// The training loop against a local test double: budgets, logs, evaluation seeding, the kept
// best policy, and what the agent is shown (terminated vs truncated).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "rl/tensorboard/event_reader.h"
#include "rl/train/evaluation.h"
#include "rl/train/kwargs_flag.h"
#include "rl/train/loop.h"
#include "tests/log_files.h"
#include "tests/scratch_dir.h"
#include "tests/unit/train_doubles.h"

namespace gymrpc::train {
namespace {

using testing::Corridor;
using testing::FadingAgent;

TEST(TrainLoopTest, AnEpisodeBudgetRunsThatManyEpisodesSeededOnce) {
  Corridor env(4, 10);
  Corridor eval_env(4, 10);
  FadingAgent agent(1000);
  absl::StatusOr<TrainingResult> result =
      Train(env, eval_env, agent, {.max_episodes = 5, .seed = 7, .eval_episodes = 3});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->episodes, 5);
  // Seed 7 starts at cell 1: two steps right reach the end.
  EXPECT_EQ(result->episode_returns, std::vector<double>(5, 1.0));
  ASSERT_EQ(env.seeds.size(), 5u);
  EXPECT_EQ(env.seeds[0], std::optional<uint64_t>(7));
  for (size_t i = 1; i < env.seeds.size(); ++i) EXPECT_FALSE(env.seeds[i].has_value());
  // Only the final evaluation ran, on its own seeds.
  EXPECT_EQ(eval_env.seeds,
            (std::vector<std::optional<uint64_t>>{2'000'000, 2'000'001, 2'000'002}));
  EXPECT_EQ(result->final_evaluation.mean_return, 1.0);
}

TEST(TrainLoopTest, AStepBudgetStopsMidEpisode) {
  Corridor env(100, 1000);
  Corridor eval_env(3, 5);
  FadingAgent agent(1000);
  absl::StatusOr<TrainingResult> result =
      Train(env, eval_env, agent, {.max_steps = 25, .eval_episodes = 1});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->steps, 25);
  EXPECT_EQ(result->episodes, 1);
  EXPECT_EQ(agent.experiences.size(), 25u);
}

TEST(TrainLoopTest, TheAgentSeesTruncationApartFromTermination) {
  Corridor env(100, 3);
  Corridor eval_env(3, 5);
  FadingAgent agent(0);  // Never moves: every episode is cut by the limit.
  ASSERT_TRUE(Train(env, eval_env, agent, {.max_episodes = 2, .eval_episodes = 1}).ok());
  ASSERT_EQ(agent.experiences.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_FALSE(agent.experiences[i].terminated);
    EXPECT_EQ(agent.experiences[i].truncated, i % 3 == 2) << i;
  }
}

TEST(TrainLoopTest, TheBestEvaluatedPolicyIsKeptAndLogged) {
  const testing::ScratchDir scratch("gymrpc_train_loop_test");
  const std::string out = scratch.dir().string();
  Corridor env(4, 10);
  Corridor eval_env(4, 10);
  FadingAgent agent(3);  // Skilled for three episodes, useless after.
  absl::StatusOr<TrainingResult> result =
      Train(env, eval_env, agent,
            {.max_episodes = 8, .eval_every_episodes = 2, .eval_episodes = 2, .out_dir = out});
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_EQ(result->best_eval_mean_return, 1.0);
  // The last policy is useless, but the kept one reaches the end.
  EXPECT_EQ(result->final_evaluation.mean_return, 1.0);
  const std::string episodes = testing::ReadFile(out + "/episodes.csv");
  EXPECT_THAT(episodes, ::testing::StartsWith(
                            "episode,total_steps,length,return,terminated,wall_seconds,skill\n"));
  EXPECT_EQ(std::count(episodes.begin(), episodes.end(), '\n'), 9);
  const std::string eval = testing::ReadFile(out + "/eval.csv");
  EXPECT_EQ(std::count(eval.begin(), eval.end(), '\n'), 5);  // Header and 4 evaluations.
  EXPECT_TRUE(std::filesystem::exists(out + "/policy"));
  EXPECT_TRUE(std::filesystem::exists(out + "/best_policy"));
}

TEST(TrainLoopTest, TensorBoardEventsFollowTheEpisodesAndEvaluations) {
  const testing::ScratchDir scratch("gymrpc_train_loop_test");
  const std::string out = scratch.dir().string();
  Corridor env(4, 10);
  Corridor eval_env(4, 10);
  FadingAgent agent(3);
  absl::StatusOr<TrainingResult> result = Train(env, eval_env, agent,
                                                {.max_episodes = 8,
                                                 .eval_every_episodes = 2,
                                                 .eval_episodes = 2,
                                                 .out_dir = out,
                                                 .tensorboard = true});
  ASSERT_TRUE(result.ok()) << result.status();
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(out + "/tensorboard")) {
    files.push_back(entry.path());
  }
  ASSERT_EQ(files.size(), 1u);
  absl::StatusOr<std::vector<tensorboard::Event>> events =
      tensorboard::ReadEventFile(files[0].string());
  ASSERT_TRUE(events.ok()) << events.status();
  std::map<std::string, std::vector<std::pair<int64_t, float>>> series;
  for (const tensorboard::Event& event : *events) {
    for (const auto& value : event.summary().value()) {
      series[value.tag()].emplace_back(event.step(), value.simple_value());
    }
  }
  // One point per episode, at the step it ended, with its return; one per evaluation.
  ASSERT_EQ(series["train/episode_return"].size(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(series["train/episode_return"][i].second, result->episode_returns[i]) << i;
  }
  EXPECT_EQ(series["train/skill"].size(), 8u);  // The agent's metric.
  ASSERT_EQ(series["eval/mean_return"].size(), 4u);
  EXPECT_EQ(series["eval/mean_return"][0].second, 1.0f);  // Still skilled at episode 2.
  EXPECT_EQ(series["eval/mean_return"][3].second, 0.0f);  // Useless by episode 8.
  EXPECT_EQ(series["eval/mean_return"][3].first, result->steps);
  EXPECT_LT(series["train/episode_length"][0].first, series["train/episode_length"][7].first);
}

TEST(TrainLoopTest, TrainingStopsOnceAnEvaluationReachesTheThreshold) {
  Corridor env(100, 1000);  // Training episodes never end within the budget...
  Corridor eval_env(3, 5);  // ...but every evaluation returns 1.
  FadingAgent agent(1000);
  for (double threshold : {1.0, 1.5}) {
    absl::StatusOr<TrainingResult> result = Train(env, eval_env, agent,
                                                  {.max_steps = 100,
                                                   .eval_every_steps = 10,
                                                   .eval_episodes = 1,
                                                   .stop_at_eval_return = threshold});
    ASSERT_TRUE(result.ok()) << result.status();
    const bool reached = threshold <= 1.0;
    EXPECT_EQ(result->stopped_early, reached);
    // Stopped mid-episode at the first evaluation, or the whole budget.
    EXPECT_EQ(result->steps, reached ? 10 : 100);
  }
}

TEST(TrainLoopTest, EvaluationShowsEveryStepToTheCallback) {
  Corridor env(4, 10);
  FadingAgent agent(1000);
  std::vector<std::pair<int, int64_t>> seen;  // (episode, position after the step)
  absl::StatusOr<Evaluation> evaluation =
      Evaluate(env, agent, 2, /*first_seed=*/0, [&](int episode, const StepResult& step) {
        seen.emplace_back(episode, step.observation.AsInt64(0));
      });
  ASSERT_TRUE(evaluation.ok()) << evaluation.status();
  // Seed 0 starts at cell 0 (three steps to the end), seed 1 at cell 1 (two).
  EXPECT_EQ(seen, (std::vector<std::pair<int, int64_t>>{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}}));
  EXPECT_EQ(evaluation->lengths, (std::vector<int64_t>{3, 2}));
}

TEST(TrainLoopTest, ABudgetIsRequired) {
  Corridor env(4, 10);
  FadingAgent agent(1);
  EXPECT_EQ(Train(env, env, agent, {}).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(KwargsFlagTest, ValuesAreTypedAsMeant) {
  absl::StatusOr<Struct> kwargs =
      ParseKwargsFlag("preset=4x4,slip=[0.8, 0.1,0.1,0],continuous=true,steps=3,map=[S.,.G]");
  ASSERT_TRUE(kwargs.ok()) << kwargs.status();
  EXPECT_EQ(kwargs->at("preset"), Value("4x4"));
  EXPECT_EQ(kwargs->at("slip"), Value(List{0.8, 0.1, 0.1, 0.0}));
  EXPECT_EQ(kwargs->at("continuous"), Value(true));
  EXPECT_EQ(kwargs->at("steps"), Value(3.0));
  EXPECT_EQ(kwargs->at("map"), Value(List{"S.", ".G"}));
  EXPECT_TRUE(ParseKwargsFlag("")->empty());
}

TEST(KwargsFlagTest, MalformedFlagsNameThePart) {
  EXPECT_THAT(std::string(ParseKwargsFlag("preset").status().message()),
              ::testing::HasSubstr("'preset' is not of the form key=value"));
  EXPECT_THAT(std::string(ParseKwargsFlag("a=1,a=2").status().message()),
              ::testing::HasSubstr("'a' is given twice"));
  EXPECT_THAT(std::string(ParseKwargsFlag("slip=[0.8,0.2").status().message()),
              ::testing::HasSubstr("unbalanced"));
}

}  // namespace
}  // namespace gymrpc::train
