#include "rl/agents/schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "rl/agents/hyperparameters.h"

namespace gymrpc::agents {
namespace {

using Values = std::map<std::string, std::string>;

Schedule MakeOk(const ScheduleConfig& config) {
  absl::StatusOr<Schedule> schedule = Schedule::Make(config);
  EXPECT_TRUE(schedule.ok()) << schedule.status();
  return schedule.ok() ? *schedule : Schedule::Constant(std::nan(""));
}

void ExpectInvalid(const ScheduleConfig& config, const std::string& needle) {
  absl::StatusOr<Schedule> schedule = Schedule::Make(config);
  ASSERT_FALSE(schedule.ok()) << needle;
  EXPECT_EQ(schedule.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(schedule.status().message(), needle)) << schedule.status();
}

TEST(ScheduleTest, ConstantNeverChanges) {
  const Schedule schedule = Schedule::Constant(0.25);
  EXPECT_EQ(schedule.Value(0), 0.25);
  EXPECT_EQ(schedule.Value(1'000'000), 0.25);
  const Schedule configured =
      MakeOk({.kind = ScheduleKind::kConstant, .initial = 0.5, .floor = 0.9, .decay = 3.0});
  EXPECT_EQ(configured.Value(7), 0.5);
}

TEST(ScheduleTest, LinearReachesTheFloorAfterTheDurationAndStays) {
  const Schedule schedule =
      MakeOk({.kind = ScheduleKind::kLinear, .initial = 1.0, .floor = 0.2, .decay_duration = 10});
  EXPECT_DOUBLE_EQ(schedule.Value(-5), 1.0);
  EXPECT_DOUBLE_EQ(schedule.Value(0), 1.0);
  EXPECT_DOUBLE_EQ(schedule.Value(1), 0.92);
  EXPECT_DOUBLE_EQ(schedule.Value(5), 0.6);
  EXPECT_DOUBLE_EQ(schedule.Value(9), 0.28);
  EXPECT_EQ(schedule.Value(10), 0.2);
  EXPECT_EQ(schedule.Value(11), 0.2);
  EXPECT_EQ(schedule.Value(1'000'000), 0.2);
}

TEST(ScheduleTest, LinearTaxiRecipeGoesFromOneToZeroOverHalfTheEpisodes) {
  // The Taxi recipe of the article *Model-free RL: an overview*: 20,000 episodes, epsilon 1 -> 0
  // over the first 10,000.
  const Schedule schedule = MakeOk(
      {.kind = ScheduleKind::kLinear, .initial = 1.0, .floor = 0.0, .decay_duration = 10'000});
  EXPECT_DOUBLE_EQ(schedule.Value(2'500), 0.75);
  EXPECT_DOUBLE_EQ(schedule.Value(5'000), 0.5);
  EXPECT_EQ(schedule.Value(10'000), 0.0);
  EXPECT_EQ(schedule.Value(19'999), 0.0);
}

TEST(ScheduleTest, ExponentialIsInitialTimesExpOfMinusRateTimesTWithAFloor) {
  const Schedule schedule =
      MakeOk({.kind = ScheduleKind::kExponential, .initial = 1.0, .floor = 0.05, .decay = 0.01});
  EXPECT_EQ(schedule.Value(0), 1.0);
  EXPECT_DOUBLE_EQ(schedule.Value(100), std::exp(-1.0));
  EXPECT_NEAR(schedule.Value(100), 0.36788, 1e-5);
  EXPECT_DOUBLE_EQ(schedule.Value(250), std::exp(-2.5));
  // exp(-0.01 t) = 0.05 at t = 299.57.
  EXPECT_GT(schedule.Value(299), 0.05);
  EXPECT_EQ(schedule.Value(300), 0.05);
  EXPECT_EQ(schedule.Value(100'000), 0.05);
  // The pendulum's Q-learning rate in *Reinforcement Learning for Control of Mechatronic Systems*,
  // section 3.1.3: 0.5 with decay 10^-3 per episode.
  const Schedule pendulum_learning_rate =
      MakeOk({.kind = ScheduleKind::kExponential, .initial = 0.5, .floor = 0.0, .decay = 1e-3});
  EXPECT_DOUBLE_EQ(pendulum_learning_rate.Value(1000), 0.5 * std::exp(-1.0));
  // No decay is constant.
  const Schedule flat = MakeOk({.kind = ScheduleKind::kExponential, .initial = 0.3});
  EXPECT_EQ(flat.Value(12345), 0.3);
}

TEST(ScheduleTest, MakeRefusesInconsistentSettingsNamingTheFlag) {
  ExpectInvalid({.name = "epsilon", .kind = ScheduleKind::kLinear, .initial = 0.1, .floor = 0.5},
                "--epsilon_min=0.5 is above --epsilon=0.1");
  ExpectInvalid(
      {.name = "epsilon", .kind = ScheduleKind::kExponential, .initial = 0.1, .floor = 0.5},
      "--epsilon_min");
  ExpectInvalid({.name = "temperature", .kind = ScheduleKind::kExponential, .decay = -0.1},
                "--temperature_decay=-0.1");
  ExpectInvalid({.name = "epsilon", .kind = ScheduleKind::kLinear, .decay_duration = 0},
                "--epsilon_decay_episodes=0");
  ExpectInvalid(
      {.name = "epsilon", .kind = ScheduleKind::kLinear, .decay_duration = 0, .unit = "steps"},
      "--epsilon_decay_steps=0");
  ExpectInvalid({.name = "learning_rate", .initial = std::nan("")}, "--learning_rate=nan");
  ExpectInvalid({.name = "learning_rate", .floor = INFINITY}, "--learning_rate_min=inf");
}

TEST(ScheduleTest, PolynomialIsInitialOverOnePlusTToThePowerWithAFloor) {
  // Power 1: the harmonic step sizes 1, 1/2, 1/3, ... of a running average.
  const Schedule harmonic =
      MakeOk({.kind = ScheduleKind::kPolynomial, .initial = 1.0, .decay = 1.0});
  EXPECT_EQ(harmonic.Value(-3), 1.0);
  EXPECT_EQ(harmonic.Value(0), 1.0);
  EXPECT_DOUBLE_EQ(harmonic.Value(1), 0.5);
  EXPECT_DOUBLE_EQ(harmonic.Value(2), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(harmonic.Value(999), 1e-3);
  const Schedule root =
      MakeOk({.kind = ScheduleKind::kPolynomial, .initial = 0.8, .floor = 0.1, .decay = 0.5});
  EXPECT_DOUBLE_EQ(root.Value(3), 0.4);
  EXPECT_DOUBLE_EQ(root.Value(15), 0.2);
  EXPECT_EQ(root.Value(99), 0.1);  // 0.08, floored.
  EXPECT_DOUBLE_EQ(
      MakeOk({.kind = ScheduleKind::kPolynomial, .initial = 1.0, .decay = 0.9}).Value(1'000'000),
      std::pow(1'000'001.0, -0.9));
  // No power is constant.
  EXPECT_EQ(MakeOk({.kind = ScheduleKind::kPolynomial, .initial = 0.3}).Value(12'345), 0.3);
  ExpectInvalid(
      {.name = "learning_rate", .kind = ScheduleKind::kPolynomial, .initial = 0.1, .floor = 0.5},
      "--learning_rate_min=0.5 is above --learning_rate=0.1: a polynomial schedule");
  Hyperparameters h(Values{{"learning_rate_schedule", "polynomial"}, {"learning_rate_decay", "1"}});
  const ScheduleConfig config = ReadScheduleConfig(h, "learning_rate", {.max_value = 1.0});
  ASSERT_TRUE(h.Finish().ok()) << h.Finish();
  EXPECT_EQ(config.kind, ScheduleKind::kPolynomial);
  EXPECT_EQ(config.decay, 1.0);
}

TEST(ScheduleTest, ReadsItsFlagsByName) {
  Hyperparameters h(Values{{"epsilon", "0.8"},
                           {"epsilon_min", "0.1"},
                           {"epsilon_schedule", "linear"},
                           {"epsilon_decay_episodes", "40"}});
  const ScheduleConfig config =
      ReadScheduleConfig(h, "epsilon", {.initial = 1.0, .floor = 0.05, .max_value = 1.0});
  ASSERT_TRUE(h.Finish().ok()) << h.Finish();
  EXPECT_EQ(config.name, "epsilon");
  EXPECT_EQ(config.kind, ScheduleKind::kLinear);
  EXPECT_EQ(config.initial, 0.8);
  EXPECT_EQ(config.floor, 0.1);
  EXPECT_EQ(config.decay, 0.0);
  EXPECT_EQ(config.decay_duration, 40);
  EXPECT_DOUBLE_EQ(MakeOk(config).Value(20), 0.45);
}

TEST(ScheduleTest, ReadUsesDefaultsAndTheUnitInTheDurationFlag) {
  Hyperparameters h(Values{{"noise_decay_steps", "7"}});
  const ScheduleConfig config = ReadScheduleConfig(
      h, "noise",
      {.initial = 0.3, .floor = 0.01, .kind = ScheduleKind::kExponential, .decay = 0.002}, "steps");
  ASSERT_TRUE(h.Finish().ok()) << h.Finish();
  EXPECT_EQ(config.kind, ScheduleKind::kExponential);
  EXPECT_EQ(config.initial, 0.3);
  EXPECT_EQ(config.floor, 0.01);
  EXPECT_EQ(config.decay, 0.002);
  EXPECT_EQ(config.decay_duration, 7);
  EXPECT_EQ(config.unit, "steps");
}

TEST(ScheduleTest, ReadReportsBadValuesThroughFinish) {
  for (const auto& [name, text, needle] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"epsilon", "1.5", "--epsilon=1.5"},
           {"epsilon_schedule", "cosine", "one of constant, linear, exponential, polynomial"},
           {"epsilon_decay", "-1", "--epsilon_decay=-1"},
           {"epsilon_decay_episodes", "0", "--epsilon_decay_episodes=0"},
           {"epsilon_decay_steps", "10", "unknown hyperparameter --epsilon_decay_steps"},
       }) {
    Hyperparameters h(Values{{name, text}});
    ReadScheduleConfig(h, "epsilon", {.max_value = 1.0});
    const absl::Status status = h.Finish();
    EXPECT_FALSE(status.ok()) << name;
    EXPECT_TRUE(absl::StrContains(status.message(), needle)) << status;
  }
}

}  // namespace
}  // namespace gymrpc::agents
