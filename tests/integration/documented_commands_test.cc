// The short gymrpc-train commands of docs/agents.md, run as written there (against a server of
// the test's own), reach the figures the page gives beside them. The long ones are run by hand
// and their output quoted on the page.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "tests/integration/tool_test.h"

namespace gymrpc::train {
namespace {

constexpr std::chrono::minutes kTimeout(5);

class DocumentedCommandsTest : public testing::ToolTest {
 protected:
  DocumentedCommandsTest() : ToolTest("documented_commands_test", kTimeout) {}

  // Runs gymrpc-train with --server and `flags` in the scratch directory; the mean return of
  // its final line, and that line in line_ (NaN when it has none).
  double Train(std::vector<std::string> flags) {
    EXPECT_EQ(Run(GYMRPC_TRAIN_PATH, std::move(flags)), 0) << err_;
    const std::string& out = out_;
    std::smatch match;
    // As scripts/learning_curves reads it.
    if (!std::regex_search(out, match, std::regex("^eval mean_return=([^ ]*) (.*)\n"))) {
      ADD_FAILURE() << out;
      return std::nan("");
    }
    line_ = match[0];
    double mean_return = std::nan("");
    EXPECT_TRUE(absl::SimpleAtod(match[1].str(), &mean_return)) << out;
    return mean_return;
  }

  std::string line_;
};

// docs/agents.md, "gymrpc-train": 8.1 over 100 fresh episodes.
TEST_F(DocumentedCommandsTest, TaxiQLearningReachesTheFigureOfItsSection) {
  const double mean_return =
      Train({"--env=Taxi-v3", "--agent=q_learning", "--episodes=3000", "--seed=0",
             "--learning_rate=0.5", "--discount=0.95", "--epsilon_schedule=linear",
             "--epsilon_decay_episodes=1500", "--epsilon_min=0", "--eval_every=250",
             "--eval_episodes=100", "--out=" + scratch_.Path("runs/taxi")});
  EXPECT_GE(mean_return, 8.1) << line_;
  EXPECT_THAT(line_, ::testing::HasSubstr("episodes=100 (best policy, from step "));
}

// docs/agents.md, "gymrpc-train": --tuned brings the stopping rule at 500, and the best policy
// is kept.
TEST_F(DocumentedCommandsTest, TunedDqnBalancesCartPole) {
  const double mean_return = Train({"--env=CartPole-v1", "--agent=dqn", "--tuned=true",
                                    "--steps=100000", "--out=" + scratch_.Path("runs/cp")});
  EXPECT_GE(mean_return, 500.0) << line_;
  EXPECT_THAT(line_, ::testing::HasSubstr("episodes=10 (best policy, from step "));
}

// docs/agents.md, "Outside the test suite": 23 for the discretised Q-learning, agent alone.
TEST_F(DocumentedCommandsTest, DiscretisedQLearningAloneOnThePendulumCartReachesItsFigure) {
  const double mean_return =
      Train({"--env=PendulumCart-v0", "--env_kwargs=mode=agent", "--agent=q_learning",
             "--episodes=300", "--eval_every=30", "--eval_episodes=5", "--observation_bins=5",
             "--observation_low=-0.3,-2,-1,-2,-1,-0.7", "--observation_high=0.3,2,1,2,1,0.7",
             "--action_levels=5", "--learning_rate=0.1", "--discount=0.98",
             "--epsilon_schedule=linear", "--epsilon_decay_episodes=200", "--epsilon_min=0.02"});
  EXPECT_GE(mean_return, 23.0) << line_;
}

}  // namespace
}  // namespace gymrpc::train
