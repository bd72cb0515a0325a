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

}  // namespace
}  // namespace gymrpc::train
