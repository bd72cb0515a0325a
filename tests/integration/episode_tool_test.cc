// gymrpc-episode as a user runs it, against a real server: it plays the policy gymrpc-train
// kept (with the same flags, frame stacking included) and traces the episode; --policy=pid plays
// the environment's own controller; the trace's rows are the episode's steps.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "tests/integration/child_process.h"
#include "tests/integration/tool_test.h"
#include "tests/log_files.h"

namespace gymrpc::train {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr std::chrono::seconds kTimeout(120);

class EpisodeToolTest : public testing::ToolTest {
 protected:
  EpisodeToolTest() : ToolTest("episode_tool_test", kTimeout) {}

  // Column `name` of a trace, a double per row (NaN for an empty cell).
  static std::vector<double> Column(const std::string& path, const std::string& name) {
    const std::vector<std::string> lines =
        absl::StrSplit(testing::ReadFile(path), '\n', absl::SkipEmpty());
    const std::vector<std::string> header = absl::StrSplit(lines.at(0), ',');
    const auto at = std::find(header.begin(), header.end(), name);
    EXPECT_NE(at, header.end()) << name;
    std::vector<double> values;
    for (size_t row = 1; row < lines.size(); ++row) {
      double value = std::nan("");
      const std::string field =
          testing::CsvField(lines[row], static_cast<int>(at - header.begin()));
      if (!field.empty()) {
        EXPECT_TRUE(absl::SimpleAtod(field, &value)) << field;
      }
      values.push_back(value);
    }
    return values;
  }
};

TEST_F(EpisodeToolTest, PlaysThePolicyGymrpcTrainKeptWithTheSameFlags) {
  const std::string run = scratch_.Path("run");
  const std::vector<std::string> shared = {"--env=CartPole-v1", "--agent=dqn", "--frame_stack=2",
                                           "--hidden=16", "--seed=3"};
  std::vector<std::string> train = shared;
  train.insert(train.end(), {"--steps=1500", "--learning_starts=200", "--eval_every=500",
                             "--eval_episodes=2", "--out=" + run, "--progress=off"});
  ASSERT_EQ(Run(GYMRPC_TRAIN_PATH, train), 0) << err_;
  EXPECT_THAT(err_, HasSubstr("Box(")) << "the stacked space is announced";

  const std::string trace = scratch_.Path("trace.csv");
  std::vector<std::string> play = shared;
  play.insert(play.end(), {"--policy=" + run + "/best_policy", "--out=" + trace});
  ASSERT_EQ(Run(GYMRPC_EPISODE_PATH, play), 0) << err_;
  ASSERT_THAT(out_, StartsWith("episode return="));

  // The trace holds the environment's own observations (4 numbers, not the stack of 8), the
  // reset first, one row per step after it, and the return the tool printed.
  const std::string header = testing::ReadFile(trace).substr(0, 200);
  EXPECT_THAT(header, HasSubstr("observation_3,action_0"));
  EXPECT_THAT(header, ::testing::Not(HasSubstr("observation_4")));
  const std::vector<double> rewards = Column(trace, "reward");
  const std::vector<double> returns = Column(trace, "return");
  ASSERT_GE(rewards.size(), 10u);
  EXPECT_TRUE(std::isnan(Column(trace, "action_0").front()));
  double total = 0.0;
  for (double reward : rewards) total += reward;
  EXPECT_DOUBLE_EQ(returns.back(), total);
  double printed = 0.0;
  const size_t begin = out_.find("return=") + 7;
  ASSERT_TRUE(absl::SimpleAtod(out_.substr(begin, out_.find(' ', begin) - begin), &printed))
      << out_;
  EXPECT_NEAR(printed, total, 1e-3 * std::max(1.0, std::abs(total)));
  EXPECT_EQ(rewards.size(), static_cast<size_t>(total) + 1) << "CartPole pays 1 per step";

  // The same command plays the same episode.
  const std::string first = testing::ReadFile(trace);
  ASSERT_EQ(Run(GYMRPC_EPISODE_PATH, play), 0) << err_;
  EXPECT_EQ(testing::ReadFile(trace), first);

  // Without the frame stack it was trained with, the policy does not fit, and says so.
  std::vector<std::string> unstacked = play;
  unstacked.erase(std::find(unstacked.begin(), unstacked.end(), "--frame_stack=2"));
  EXPECT_EQ(Run(GYMRPC_EPISODE_PATH, unstacked), 1);
  EXPECT_THAT(err_, HasSubstr("gymrpc-episode:"));
  EXPECT_THAT(err_, HasSubstr("Box("));
}

TEST_F(EpisodeToolTest, ThePidPolicyPlaysTheEnvironmentsOwnController) {
  const std::string trace = scratch_.Path("pid.csv");
  ASSERT_EQ(
      Run(GYMRPC_EPISODE_PATH, {"--env=Elevator-v0", "--policy=pid", "--seed=3", "--out=" + trace}),
      0)
      << err_;
  const std::vector<double> torque = Column(trace, "info_torque");
  const std::vector<double> pid_torque = Column(trace, "info_pid_torque");
  ASSERT_EQ(torque.size(), 701u);  // The reset and 700 steps of 0.1 s.
  for (size_t k = 1; k < torque.size(); ++k) ASSERT_EQ(torque[k], pid_torque[k]) << k;
  EXPECT_EQ(Column(trace, "time").back(), 70.0);
  // The PID tracks the setpoint within centimetres.
  const std::vector<double> setpoint = Column(trace, "observation_0");
  const std::vector<double> position = Column(trace, "observation_1");
  for (size_t k = 0; k < setpoint.size(); ++k) ASSERT_LT(std::abs(setpoint[k] - position[k]), 0.05);
}

TEST_F(EpisodeToolTest, MistakesAreNamed) {
  EXPECT_EQ(Run(GYMRPC_EPISODE_PATH, {"--env=Elevator-v0", "--out=x.csv"}), 1);
  EXPECT_THAT(err_, HasSubstr("--policy and --out are required"));
  EXPECT_EQ(Run(GYMRPC_EPISODE_PATH, {"--env=CartPole-v1", "--policy=nowhere", "--out=x.csv"}), 1);
  EXPECT_THAT(err_, HasSubstr("--agent"));
  EXPECT_EQ(Run(GYMRPC_EPISODE_PATH, {"--env=CartPole-v1", "--agent=dqn",
                                      "--policy=" + scratch_.Path("missing"), "--out=x.csv"}),
            1);
  EXPECT_THAT(err_, HasSubstr("missing"));
}

}  // namespace
}  // namespace gymrpc::train
