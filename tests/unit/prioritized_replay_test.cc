// Prioritized replay: the sum tree's sums and lookups (boundaries, zeros, rounding past the
// total), priorities and importance weights by hand, stratified draws, sampling frequencies
// proportional to the priorities, and beta's annealing.
#include "rl/agents/prioritized_replay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "common/rng.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/sum_tree.h"

namespace gymrpc::agents {
namespace {

TEST(SumTreeTest, SumsAndFindsByPrefix) {
  SumTree tree(5);  // not a power of two
  const std::vector<double> values = {1.0, 0.0, 2.5, 0.5, 3.0};
  for (int i = 0; i < 5; ++i) tree.Set(i, values[i]);
  EXPECT_DOUBLE_EQ(tree.Total(), 7.0);
  EXPECT_EQ(tree.Find(0.0), 0);
  EXPECT_EQ(tree.Find(0.999), 0);
  EXPECT_EQ(tree.Find(1.0), 2);  // index 1 holds nothing
  EXPECT_EQ(tree.Find(3.49), 2);
  EXPECT_EQ(tree.Find(3.5), 3);
  EXPECT_EQ(tree.Find(3.99), 3);
  EXPECT_EQ(tree.Find(4.0), 4);
  EXPECT_EQ(tree.Find(6.999), 4);
  // Past the total, as rounding may give: the last index with a value.
  EXPECT_EQ(tree.Find(7.0), 4);
  tree.Set(4, 0.0);
  EXPECT_DOUBLE_EQ(tree.Total(), 4.0);
  EXPECT_EQ(tree.Find(4.5), 3);
  EXPECT_DOUBLE_EQ(tree.Get(2), 2.5);
  // Overwriting recomputes every sum.
  for (int round = 0; round < 1000; ++round) tree.Set(round % 5, 0.1 * (round % 7));
  double sum = 0.0;
  for (int i = 0; i < 5; ++i) sum += tree.Get(i);
  EXPECT_NEAR(tree.Total(), sum, 1e-12);
}

PrioritizedReplayConfig Config(double alpha, double beta) {
  return {.alpha = alpha, .beta = beta, .beta_steps = 100, .epsilon = 0.01};
}

TEST(ReplayPrioritiesTest, NewSlotsGetTheLargestPrioritySoFar) {
  ReplayPriorities priorities(8, Config(0.6, 0.4));
  priorities.Added(0);
  priorities.Added(1);
  EXPECT_DOUBLE_EQ(priorities.Probability(0), 0.5);
  const std::vector<int64_t> slots = {0, 1};
  Eigen::RowVectorXf td(2);
  td << 2.99f, -0.49f;
  priorities.Update(slots, td);
  EXPECT_NEAR(priorities.max_priority(), 3.0, 1e-6);
  priorities.Added(2);
  // p = (|delta| + 0.01)^0.6: 3^0.6, 0.5^0.6 and the new slot's max 3^0.6.
  const double p0 = std::pow(3.0, 0.6), p1 = std::pow(0.5, 0.6);
  const double total = 2 * p0 + p1;
  EXPECT_NEAR(priorities.Probability(0), p0 / total, 1e-6);
  EXPECT_NEAR(priorities.Probability(1), p1 / total, 1e-6);
  EXPECT_NEAR(priorities.Probability(2), p0 / total, 1e-6);
}

TEST(ReplayPrioritiesTest, ImportanceWeightsByHand) {
  ReplayPriorities priorities(4, Config(1.0, 0.5));
  for (int i = 0; i < 4; ++i) priorities.Added(i);
  const std::vector<int64_t> all = {0, 1, 2, 3};
  Eigen::RowVectorXf td(4);
  td << 0.99f, 1.99f, 3.99f, 1.99f;  // priorities 1, 2, 4, 2 of a total 9
  priorities.Update(all, td);
  Rng rng(1);
  std::vector<int64_t> slots;
  Eigen::RowVectorXf weights;
  priorities.Sample(64, 4, 0.5, rng, &slots, &weights);
  // w = (N P)^-beta / max: the rarest slot (0) has the largest weight, 1.
  auto weight = [](double p) { return std::pow(4.0 * p / 9.0, -0.5) / std::pow(4.0 / 9.0, -0.5); };
  bool saw_zero = false;
  for (int j = 0; j < 64; ++j) {
    const double p = slots[j] == 0 ? 1.0 : slots[j] == 2 ? 4.0 : 2.0;
    EXPECT_NEAR(weights(j), weight(p), 1e-6) << slots[j];
    saw_zero = saw_zero || slots[j] == 0;
  }
  ASSERT_TRUE(saw_zero);  // so that the max really is slot 0's
  EXPECT_FLOAT_EQ(weights.maxCoeff(), 1.0f);
}

TEST(ReplayPrioritiesTest, DrawsAreStratified) {
  // Equal priorities and a batch as large as the buffer: one draw in each segment, so every
  // slot exactly once.
  ReplayPriorities priorities(6, Config(0.6, 0.4));
  for (int i = 0; i < 6; ++i) priorities.Added(i);
  Rng rng(2);
  std::vector<int64_t> slots;
  Eigen::RowVectorXf weights;
  for (int round = 0; round < 20; ++round) {
    priorities.Sample(6, 6, 0.4, rng, &slots, &weights);
    EXPECT_EQ(slots, (std::vector<int64_t>{0, 1, 2, 3, 4, 5}));
    for (int j = 0; j < 6; ++j) EXPECT_FLOAT_EQ(weights(j), 1.0f);
  }
}

TEST(ReplayPrioritiesTest, SamplesInProportionToPriority) {
  const int n = 5;
  ReplayPriorities priorities(n, Config(0.6, 0.4));
  for (int i = 0; i < n; ++i) priorities.Added(i);
  std::vector<int64_t> all = {0, 1, 2, 3, 4};
  Eigen::RowVectorXf td(n);
  td << 0.09f, 0.49f, 0.99f, 1.99f, 4.99f;
  priorities.Update(all, td);
  Rng rng(3);
  std::vector<int64_t> slots;
  Eigen::RowVectorXf weights;
  std::vector<double> counts(n, 0.0);
  const int rounds = 2000, batch = 32;
  for (int r = 0; r < rounds; ++r) {
    priorities.Sample(batch, n, 0.4, rng, &slots, &weights);
    for (int64_t slot : slots) ++counts[slot];
  }
  // Chi-squared with 4 degrees of freedom: P(chi2 > 18.5) = 0.001. (Stratified draws vary less
  // than independent ones, so this errs on the safe side.)
  double chi2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double expected = rounds * batch * priorities.Probability(i);
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 18.5);
  EXPECT_NEAR(priorities.Probability(4) / priorities.Probability(0), std::pow(50.0, 0.6), 1e-3);
}

TEST(ReplayPrioritiesTest, BetaAnnealsLinearlyToOne) {
  const PrioritizedReplayConfig config = Config(0.6, 0.4);
  EXPECT_DOUBLE_EQ(PrioritizedReplayBeta(config, 0), 0.4);
  EXPECT_DOUBLE_EQ(PrioritizedReplayBeta(config, 50), 0.7);
  EXPECT_DOUBLE_EQ(PrioritizedReplayBeta(config, 100), 1.0);
  EXPECT_DOUBLE_EQ(PrioritizedReplayBeta(config, 1000), 1.0);
}

TEST(ReplayPrioritiesTest, ReadsAndChecksItsFlags) {
  Hyperparameters h(std::map<std::string, std::string>{{"prioritized_replay_alpha", "0.7"},
                                                       {"prioritized_replay_beta_steps", "500"}});
  const PrioritizedReplayConfig config = ReadPrioritizedReplayConfig(h);
  ASSERT_TRUE(h.Finish().ok());
  EXPECT_DOUBLE_EQ(config.alpha, 0.7);
  EXPECT_DOUBLE_EQ(config.beta, 0.4);
  EXPECT_EQ(config.beta_steps, 500);
  EXPECT_DOUBLE_EQ(config.epsilon, 1e-6);
  EXPECT_TRUE(ValidatePrioritizedReplayConfig(config).ok());
  EXPECT_FALSE(ValidatePrioritizedReplayConfig({.beta = 1.5}).ok());
  EXPECT_FALSE(ValidatePrioritizedReplayConfig({.epsilon = 0.0}).ok());
}

}  // namespace
}  // namespace gymrpc::agents
