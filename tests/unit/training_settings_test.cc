#include "rl/train/training_settings.h"

#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "rl/train/command_line.h"

namespace gymrpc::train {
namespace {

using ::testing::HasSubstr;

absl::StatusOr<TrainingSettings> FromFlags(std::vector<std::string> arguments) {
  arguments.insert(arguments.begin(), "gymrpc-train");
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  FlagNames names;
  names.tool = TrainingFlagNames();
  names.switches = {"tuned"};
  absl::StatusOr<CommandLine> flags =
      CommandLine::Parse(static_cast<int>(argv.size()), argv.data(), names);
  if (!flags.ok()) return flags.status();
  return TrainingSettingsFromFlags(*flags);
}

TEST(TrainingSettingsTest, OneUnstackedEnvironmentByDefault) {
  absl::StatusOr<TrainingSettings> settings = FromFlags({"--env=CartPole-v1", "--agent=dqn"});
  ASSERT_TRUE(settings.ok()) << settings.status();
  EXPECT_EQ(settings->frame_stack, 1);
  EXPECT_EQ(settings->num_envs, 0);
}

TEST(TrainingSettingsTest, FrameStackAndNumEnvsAreRead) {
  absl::StatusOr<TrainingSettings> settings =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--frame_stack=2", "--num_envs=8"});
  ASSERT_TRUE(settings.ok()) << settings.status();
  EXPECT_EQ(settings->frame_stack, 2);
  EXPECT_EQ(settings->num_envs, 8);
}

TEST(TrainingSettingsTest, OutOfRangeCountsAreRefusedNamingTheFlagAndItsRange) {
  const absl::Status no_frames =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--frame_stack=0"}).status();
  EXPECT_EQ(no_frames.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(no_frames.message(), HasSubstr("--frame_stack must be in [1, 1000], got 0"));
  const absl::Status too_many_copies =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--num_envs=5000"}).status();
  EXPECT_EQ(too_many_copies.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(too_many_copies.message(), HasSubstr("--num_envs must be in [0, 1024]"));
  const absl::Status negative =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--num_envs=-2"}).status();
  EXPECT_EQ(negative.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(negative.message(), HasSubstr("--num_envs"));
}

TEST(TrainingSettingsTest, WithoutEvalEveryARunIsEvaluatedTwentyTimesOverItsBudget) {
  absl::StatusOr<TrainingSettings> steps =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--steps=30000"});
  ASSERT_TRUE(steps.ok()) << steps.status();
  EXPECT_EQ(steps->loop.eval_every_steps, 1500);
  EXPECT_EQ(steps->loop.eval_every_episodes, 0);
  EXPECT_EQ(steps->loop.eval_episodes, 10);
  EXPECT_FALSE(steps->loop.stop_at_eval_return.has_value());
  absl::StatusOr<TrainingSettings> episodes =
      FromFlags({"--env=Taxi-v3", "--agent=q_learning", "--episodes=3000"});
  ASSERT_TRUE(episodes.ok()) << episodes.status();
  EXPECT_EQ(episodes->loop.eval_every_episodes, 150);
  EXPECT_EQ(episodes->loop.eval_every_steps, 0);
  // Rounded up, so never more than twenty evaluations.
  absl::StatusOr<TrainingSettings> odd =
      FromFlags({"--env=Taxi-v3", "--agent=q_learning", "--episodes=30"});
  ASSERT_TRUE(odd.ok()) << odd.status();
  EXPECT_EQ(odd->loop.eval_every_episodes, 2);
  absl::StatusOr<TrainingSettings> tiny =
      FromFlags({"--env=Taxi-v3", "--agent=q_learning", "--episodes=3"});
  ASSERT_TRUE(tiny.ok()) << tiny.status();
  EXPECT_EQ(tiny->loop.eval_every_episodes, 1);
  // Without a budget (gymrpc-train --load) there is nothing to evaluate periodically.
  absl::StatusOr<TrainingSettings> none = FromFlags({"--env=Taxi-v3", "--agent=q_learning"});
  ASSERT_TRUE(none.ok()) << none.status();
  EXPECT_EQ(none->loop.eval_every_steps, 0);
  EXPECT_EQ(none->loop.eval_every_episodes, 0);
}

TEST(TrainingSettingsTest, AGivenEvalEveryIsTheCadenceAndZeroTurnsEvaluationsOff) {
  absl::StatusOr<TrainingSettings> given =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--steps=30000", "--eval_every=700"});
  ASSERT_TRUE(given.ok()) << given.status();
  EXPECT_EQ(given->loop.eval_every_steps, 700);
  absl::StatusOr<TrainingSettings> off =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--steps=30000", "--eval_every=0"});
  ASSERT_TRUE(off.ok()) << off.status();
  EXPECT_EQ(off->loop.eval_every_steps, 0);
  EXPECT_EQ(off->loop.eval_every_episodes, 0);
  // --tuned's stopping rule needs evaluations; with them off it is dropped, not an error.
  absl::StatusOr<TrainingSettings> tuned_off = FromFlags(
      {"--env=CartPole-v1", "--agent=dqn", "--steps=30000", "--tuned=true", "--eval_every=0"});
  ASSERT_TRUE(tuned_off.ok()) << tuned_off.status();
  EXPECT_EQ(tuned_off->loop.eval_every_steps, 0);
  EXPECT_FALSE(tuned_off->loop.stop_at_eval_return.has_value());
}

TEST(TrainingSettingsTest, AStopRuleNeedsEvaluationsButNotAnExplicitEvalEvery) {
  absl::StatusOr<TrainingSettings> by_default =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--steps=30000", "--stop_at_eval_return=475"});
  ASSERT_TRUE(by_default.ok()) << by_default.status();
  EXPECT_EQ(by_default->loop.stop_at_eval_return, 475.0);
  EXPECT_EQ(by_default->loop.eval_every_steps, 1500);
  const absl::Status off = FromFlags({"--env=CartPole-v1", "--agent=dqn", "--steps=30000",
                                      "--eval_every=0", "--stop_at_eval_return=475"})
                               .status();
  EXPECT_EQ(off.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(off.message(), HasSubstr("--stop_at_eval_return needs periodic evaluations"));
}

TEST(TrainingSettingsTest, TunedBringsTheResultsCadenceEpisodesAndStopRule) {
  absl::StatusOr<TrainingSettings> settings =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--steps=30000", "--tuned=true"});
  ASSERT_TRUE(settings.ok()) << settings.status();
  EXPECT_EQ(settings->loop.eval_every_steps, 2500);
  EXPECT_EQ(settings->loop.eval_episodes, 10);
  EXPECT_EQ(settings->loop.stop_at_eval_return, 500.0);
  // The loop's settings are not hyperparameters: the agent never sees them.
  EXPECT_FALSE(settings->hyperparameters.contains("eval_every"));
  EXPECT_FALSE(settings->hyperparameters.contains("stop_at_eval_return"));
  EXPECT_EQ(settings->hyperparameters.at("train_frequency"), "256");
  absl::StatusOr<TrainingSettings> pendulum =
      FromFlags({"--env=Pendulum-v1", "--agent=td3", "--steps=20000", "--tuned=true"});
  ASSERT_TRUE(pendulum.ok()) << pendulum.status();
  EXPECT_EQ(pendulum->loop.eval_every_steps, 2000);
  EXPECT_EQ(pendulum->loop.stop_at_eval_return, -146.0);
}

TEST(TrainingSettingsTest, ExplicitLoopFlagsWinOverTuned) {
  absl::StatusOr<TrainingSettings> settings =
      FromFlags({"--env=CartPole-v1", "--agent=dqn", "--steps=30000", "--tuned=true",
                 "--eval_every=1000", "--eval_episodes=3", "--stop_at_eval_return=200"});
  ASSERT_TRUE(settings.ok()) << settings.status();
  EXPECT_EQ(settings->loop.eval_every_steps, 1000);
  EXPECT_EQ(settings->loop.eval_episodes, 3);
  EXPECT_EQ(settings->loop.stop_at_eval_return, 200.0);
}

TEST(TrainingSettingsTest, TunedWithoutLoopSettingsKeepsTheDefaultCadence) {
  absl::StatusOr<TrainingSettings> settings =
      FromFlags({"--env=Taxi-v3", "--agent=q_learning", "--episodes=3000", "--tuned=true"});
  ASSERT_TRUE(settings.ok()) << settings.status();
  EXPECT_EQ(settings->loop.eval_every_episodes, 150);
  EXPECT_EQ(settings->loop.eval_episodes, 10);
  EXPECT_FALSE(settings->loop.stop_at_eval_return.has_value());
}

}  // namespace
}  // namespace gymrpc::train
