// gymrpc-train's defaults as a user meets them, against a real server: without --eval_every a run
// is evaluated twenty times over its budget and the final line evaluates the best evaluated
// policy, saying so; --eval_every=0 turns the evaluations off and the final line evaluates the
// last policy; --load's line names the file it evaluated.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "tests/integration/tool_test.h"

namespace gymrpc::train {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

constexpr std::chrono::seconds kTimeout(120);

class TrainToolTest : public testing::ToolTest {
 protected:
  TrainToolTest() : ToolTest("train_tool_test", kTimeout) {}

  // Runs gymrpc-train with --server and `flags`; its exit code, stdout in out_, stderr in err_.
  int Train(std::vector<std::string> flags) { return Run(GYMRPC_TRAIN_PATH, std::move(flags)); }

  // A small, quick DQN on CartPole-v1 with 400 steps, its files in `run`.
  static std::vector<std::string> SmallRun(const std::string& run) {
    return {"--env=CartPole-v1", "--agent=dqn",       "--hidden=16", "--learning_starts=100",
            "--steps=400",       "--eval_episodes=2", "--seed=1",    "--out=" + run};
  }
};

TEST_F(TrainToolTest, WithoutEvalEveryTheBestOfTwentyEvaluationsIsKeptAndEvaluated) {
  const std::string run = scratch_.Path("run");
  ASSERT_EQ(Train(SmallRun(run)), 0) << err_;

  // Every 400 / 20 = 20 steps.
  const std::vector<std::string> evaluations = testing::DataRows(run + "/eval.csv");
  ASSERT_EQ(evaluations.size(), 20u);
  int64_t best_step = -1;
  double best_return = 0.0;
  for (size_t i = 0; i < evaluations.size(); ++i) {
    int64_t step = -1;
    ASSERT_TRUE(absl::SimpleAtoi(testing::CsvField(evaluations[i], 0), &step));
    EXPECT_EQ(step, static_cast<int64_t>(20 * (i + 1)));
    if (testing::CsvField(evaluations[i], 5) == "1") {
      best_step = step;
      ASSERT_TRUE(absl::SimpleAtod(testing::CsvField(evaluations[i], 2), &best_return));
    }
  }
  ASSERT_GE(best_step, 0);
  EXPECT_TRUE(std::filesystem::exists(run + "/best_policy"));
  // The fields scripts read come first, as before; then which policy was evaluated.
  EXPECT_THAT(out_, MatchesRegex(absl::StrCat(
                        "eval mean_return=[^ ]+ std=[^ ]+ episodes=2 \\(best policy, from step ",
                        best_step, "\\)\n")));
  EXPECT_THAT(err_,
              HasSubstr(absl::StrCat("best evaluation ", best_return, " at step ", best_step)));
}

TEST_F(TrainToolTest, EvalEveryZeroTurnsEvaluationsOffAndTheLastPolicyIsEvaluated) {
  const std::string run = scratch_.Path("run");
  std::vector<std::string> flags = SmallRun(run);
  flags.push_back("--eval_every=0");
  ASSERT_EQ(Train(flags), 0) << err_;
  EXPECT_TRUE(testing::DataRows(run + "/eval.csv").empty());
  EXPECT_FALSE(std::filesystem::exists(run + "/best_policy"));
  EXPECT_TRUE(std::filesystem::exists(run + "/policy"));
  EXPECT_THAT(out_,
              MatchesRegex("eval mean_return=[^ ]+ std=[^ ]+ episodes=2 \\(last policy\\)\n"));

  // A stopping rule without evaluations is refused.
  flags.push_back("--stop_at_eval_return=500");
  EXPECT_EQ(Train(flags), 1);
  EXPECT_THAT(err_, HasSubstr("--stop_at_eval_return needs periodic evaluations"));
}

TEST_F(TrainToolTest, LoadsLineNamesThePolicyItEvaluated) {
  const std::string run = scratch_.Path("run");
  ASSERT_EQ(Train(SmallRun(run)), 0) << err_;
  ASSERT_EQ(Train({"--env=CartPole-v1", "--agent=dqn", "--hidden=16",
                   "--load=" + run + "/best_policy", "--eval_episodes=3"}),
            0)
      << err_;
  EXPECT_THAT(out_, ContainsRegex("^eval mean_return=[^ ]+ std=[^ ]+ episodes=3 \\(loaded from .*"
                                  "best_policy\\)\n$"));
}

}  // namespace
}  // namespace gymrpc::train
