#include "rl/agents/exploration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "common/rng.h"
#include "rl/agents/hyperparameters.h"

namespace gymrpc::agents {
namespace {

using Values = std::map<std::string, std::string>;

constexpr int kDraws = 20'000;

// How often each action is drawn in kDraws calls.
template <typename Draw>
std::vector<double> Frequencies(size_t num_actions, Draw draw) {
  std::vector<double> counts(num_actions, 0.0);
  for (int i = 0; i < kDraws; ++i) counts[static_cast<size_t>(draw())] += 1.0;
  for (double& count : counts) count /= kDraws;
  return counts;
}

void ExpectNearAll(const std::vector<double>& actual, const std::vector<double>& expected,
                   double tolerance) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < actual.size(); ++i) {
    EXPECT_NEAR(actual[i], expected[i], tolerance) << "action " << i;
  }
}

TEST(ExplorationTest, GreedyActionWithAUniqueMaximumDrawsNothing) {
  const std::vector<double> values = {0.5, -1.0, 2.0, 1.9};
  Rng rng(7);
  Rng untouched(7);
  EXPECT_EQ(GreedyAction(values, rng), 2);
  EXPECT_EQ(rng.NextUint64(), untouched.NextUint64());
  EXPECT_EQ(FirstGreedyAction(values), 2);
}

TEST(ExplorationTest, GreedyActionBreaksTiesUniformly) {
  const std::vector<double> values = {1.0, 3.0, 3.0, 0.0, 3.0};
  Rng rng(1);
  ExpectNearAll(Frequencies(values.size(), [&] { return GreedyAction(values, rng); }),
                {0.0, 1.0 / 3, 1.0 / 3, 0.0, 1.0 / 3}, 0.01);
  EXPECT_EQ(FirstGreedyAction(values), 1);
  const std::vector<double> zeros(6, 0.0);
  ExpectNearAll(Frequencies(zeros.size(), [&] { return GreedyAction(zeros, rng); }),
                std::vector<double>(6, 1.0 / 6), 0.01);
}

TEST(ExplorationTest, EpsilonGreedyFrequencies) {
  const std::vector<double> values = {0.1, 0.2, 0.9, 0.4};
  Rng rng(2);
  // P(greedy) = 1 - epsilon + epsilon / 4, P(other) = epsilon / 4.
  ExpectNearAll(Frequencies(values.size(), [&] { return EpsilonGreedyAction(values, 0.3, rng); }),
                {0.075, 0.075, 0.775, 0.075}, 0.01);
  ExpectNearAll(Frequencies(values.size(), [&] { return EpsilonGreedyAction(values, 1.0, rng); }),
                {0.25, 0.25, 0.25, 0.25}, 0.01);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(EpsilonGreedyAction(values, 0.0, rng), 2);
}

TEST(ExplorationTest, EpsilonGreedyIsDeterministicForASeed) {
  const std::vector<double> values = {0.0, 1.0, 1.0};
  Rng a(42);
  Rng b(42);
  Rng c(43);
  std::vector<int64_t> from_a, from_b, from_c;
  for (int i = 0; i < 200; ++i) {
    from_a.push_back(EpsilonGreedyAction(values, 0.5, a));
    from_b.push_back(EpsilonGreedyAction(values, 0.5, b));
    from_c.push_back(EpsilonGreedyAction(values, 0.5, c));
  }
  EXPECT_EQ(from_a, from_b);
  EXPECT_NE(from_a, from_c);
}

TEST(ExplorationTest, SoftmaxProbabilitiesFollowTheFormula) {
  const std::vector<double> values = {1.0, 2.0, 3.0, 2.5};
  for (double temperature : {0.1, 0.5, 1.0, 4.0}) {
    double total = 0.0;
    for (double v : values) total += std::exp(v / temperature);
    const std::vector<double> p = SoftmaxProbabilities(values, temperature);
    ASSERT_EQ(p.size(), values.size());
    for (size_t a = 0; a < values.size(); ++a) {
      EXPECT_NEAR(p[a], std::exp(values[a] / temperature) / total, 1e-15) << temperature;
    }
  }
}

TEST(ExplorationTest, SoftmaxIsStableForLargeValuesAndSmallTemperatures) {
  // exp(1000 / 0.01) overflows; exp((v - max) / T) does not.
  const std::vector<double> values = {1000.0, 1001.0, -1e6};
  const std::vector<double> p = SoftmaxProbabilities(values, 0.5);
  EXPECT_NEAR(p[0], 1.0 / (1.0 + std::exp(2.0)), 1e-15);
  EXPECT_NEAR(p[1], 1.0 / (1.0 + std::exp(-2.0)), 1e-15);
  EXPECT_EQ(p[2], 0.0);
  const std::vector<double> cold = SoftmaxProbabilities(values, 1e-3);
  EXPECT_EQ(cold[1], 1.0);
  EXPECT_EQ(cold[0], 0.0);
  // T = 0: uniform over the maxima.
  EXPECT_EQ(SoftmaxProbabilities(std::vector<double>{2.0, 5.0, 5.0}, 0.0),
            (std::vector<double>{0.0, 0.5, 0.5}));
}

TEST(ExplorationTest, SoftmaxActionFrequenciesMatchTheProbabilities) {
  const std::vector<double> values = {0.0, 1.0, 2.0};
  Rng rng(3);
  const std::vector<double> p = SoftmaxProbabilities(values, 1.0);
  ExpectNearAll(Frequencies(values.size(), [&] { return SoftmaxAction(values, 1.0, rng); }), p,
                0.01);
  // A huge temperature is nearly uniform, a tiny one greedy.
  ExpectNearAll(Frequencies(values.size(), [&] { return SoftmaxAction(values, 1e6, rng); }),
                {1.0 / 3, 1.0 / 3, 1.0 / 3}, 0.01);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(SoftmaxAction(values, 1e-4, rng), 2);
}

TEST(ExplorationTest, ExplorationFollowsItsSchedule) {
  ExplorationConfig config;
  config.epsilon = {.name = "epsilon",
                    .kind = ScheduleKind::kLinear,
                    .initial = 1.0,
                    .floor = 0.0,
                    .decay_duration = 10};
  absl::StatusOr<Exploration> exploration = Exploration::Make(config);
  ASSERT_TRUE(exploration.ok()) << exploration.status();
  EXPECT_EQ(exploration->parameter_name(), "epsilon");
  EXPECT_DOUBLE_EQ(exploration->Value(5), 0.5);
  const std::vector<double> values = {0.0, 0.0, 1.0, 0.0};
  Rng rng(4);
  // t = 0: epsilon 1, uniform; t = 10: epsilon 0, greedy.
  ExpectNearAll(Frequencies(values.size(), [&] { return exploration->Select(values, 0, rng); }),
                {0.25, 0.25, 0.25, 0.25}, 0.01);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(exploration->Select(values, 10, rng), 2);
}

TEST(ExplorationTest, SoftmaxExplorationUsesTheTemperature) {
  ExplorationConfig config;
  config.kind = ExplorationKind::kSoftmax;
  config.temperature = {.name = "temperature", .kind = ScheduleKind::kConstant, .initial = 0.5};
  absl::StatusOr<Exploration> exploration = Exploration::Make(config);
  ASSERT_TRUE(exploration.ok()) << exploration.status();
  EXPECT_EQ(exploration->parameter_name(), "temperature");
  const std::vector<double> values = {0.0, 0.5, 1.0};
  Rng rng(5);
  ExpectNearAll(Frequencies(values.size(), [&] { return exploration->Select(values, 3, rng); }),
                SoftmaxProbabilities(values, 0.5), 0.01);
}

TEST(ExplorationTest, MakeRefusesOutOfRangeValues) {
  ExplorationConfig epsilon;
  epsilon.epsilon.initial = 1.5;
  absl::StatusOr<Exploration> bad = Exploration::Make(epsilon);
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(absl::StrContains(bad.status().message(), "--epsilon=1.5")) << bad.status();

  ExplorationConfig temperature;
  temperature.kind = ExplorationKind::kSoftmax;
  temperature.temperature.floor = -1.0;
  bad = Exploration::Make(temperature);
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(absl::StrContains(bad.status().message(), "--temperature_min=-1")) << bad.status();
}

TEST(ExplorationTest, ReadsOnlyTheChosenExplorationsFlags) {
  Hyperparameters softmax(
      Values{{"exploration", "softmax"}, {"temperature", "2"}, {"temperature_decay", "0.1"}});
  const ExplorationConfig config = ReadExplorationConfig(softmax);
  ASSERT_TRUE(softmax.Finish().ok()) << softmax.Finish();
  EXPECT_EQ(config.kind, ExplorationKind::kSoftmax);
  EXPECT_EQ(config.temperature.initial, 2.0);
  EXPECT_EQ(config.temperature.decay, 0.1);
  EXPECT_EQ(config.temperature.floor, 0.05);

  Hyperparameters mixed(Values{{"exploration", "softmax"}, {"epsilon", "0.5"}});
  ReadExplorationConfig(mixed);
  EXPECT_TRUE(absl::StrContains(mixed.Finish().message(), "unknown hyperparameter --epsilon"));

  Hyperparameters defaults;
  const ExplorationConfig default_config = ReadExplorationConfig(defaults);
  EXPECT_EQ(default_config.kind, ExplorationKind::kEpsilonGreedy);
  EXPECT_EQ(default_config.epsilon.initial, 1.0);
  EXPECT_EQ(default_config.epsilon.floor, 0.05);
  EXPECT_EQ(default_config.epsilon.kind, ScheduleKind::kExponential);
  EXPECT_EQ(default_config.epsilon.decay, 0.01);

  Hyperparameters bad(Values{{"exploration", "boltzmann"}});
  ReadExplorationConfig(bad);
  EXPECT_TRUE(absl::StrContains(bad.Finish().message(), "epsilon_greedy, softmax"));
}

}  // namespace
}  // namespace gymrpc::agents
