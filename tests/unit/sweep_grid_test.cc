// gymrpc-sweep's --grid syntax (lists, log: and lin: ranges, ';' for list values), the order of
// a grid's combinations, and the runs planned from them with their names.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rl/sweep/grid.h"
#include "rl/sweep/sweep_plan.h"

namespace gymrpc::sweep {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<std::string> ValuesOf(const std::string& flag) {
  absl::StatusOr<GridAxis> axis = ParseGridFlag(flag);
  EXPECT_TRUE(axis.ok()) << axis.status();
  return axis.ok() ? axis->values : std::vector<std::string>{};
}

std::string ErrorOf(const std::string& flag) {
  absl::StatusOr<GridAxis> axis = ParseGridFlag(flag);
  EXPECT_EQ(axis.status().code(), absl::StatusCode::kInvalidArgument) << flag;
  return std::string(axis.status().message());
}

TEST(GridFlagTest, AListKeepsItsValuesAsGivenInOrder) {
  absl::StatusOr<GridAxis> axis = ParseGridFlag("epsilon_decay=1e-3,3e-3,1e-2");
  ASSERT_TRUE(axis.ok()) << axis.status();
  EXPECT_EQ(axis->name, "epsilon_decay");
  EXPECT_THAT(axis->values, ElementsAre("1e-3", "3e-3", "1e-2"));
  EXPECT_THAT(ValuesOf("epsilon_schedule=linear,exponential"),
              ElementsAre("linear", "exponential"));
}

TEST(GridFlagTest, ALogRangeIsEvenlySpacedOnALogScale) {
  // The exploration decays that *Reinforcement Learning for Control of Mechatronic Systems*,
  // section 3.1.3, swept: 10^-3, 10^-2.5, ..., 10^-1.
  EXPECT_THAT(ValuesOf("epsilon_decay=log:1e-3:1e-1:5"),
              ElementsAre("0.001", "0.00316228", "0.01", "0.0316228", "0.1"));
  EXPECT_THAT(ValuesOf("x=log:100:1:3"), ElementsAre("100", "10", "1"));
  EXPECT_THAT(ValuesOf("x=log:-1:-100:3"), ElementsAre("-1", "-10", "-100"));
  EXPECT_THAT(ValuesOf("x=log:0.5:8:1"), ElementsAre("0.5"));
}

TEST(GridFlagTest, ALinearRangeIsEvenlySpaced) {
  EXPECT_THAT(ValuesOf("discount=lin:0:1:5"), ElementsAre("0", "0.25", "0.5", "0.75", "1"));
  EXPECT_THAT(ValuesOf("buffer_size=lin:1000:3000:3"), ElementsAre("1000", "2000", "3000"));
}

TEST(GridFlagTest, RangesAndValuesMix) {
  EXPECT_THAT(ValuesOf("learning_rate=0,log:0.01:1:3,0.5"),
              ElementsAre("0", "0.01", "0.1", "1", "0.5"));
}

TEST(GridFlagTest, SemicolonsSeparateValuesThatAreLists) {
  EXPECT_THAT(ValuesOf("hidden=64,64;128,128;256"), ElementsAre("64,64", "128,128", "256"));
}

TEST(GridFlagTest, MalformedFlagsAreErrorsThatNameTheProblem) {
  EXPECT_THAT(ErrorOf("learning_rate"), HasSubstr("expected NAME=VALUES"));
  EXPECT_THAT(ErrorOf("=0.1"), HasSubstr("expected NAME=VALUES"));
  EXPECT_THAT(ErrorOf("learning_rate="), HasSubstr("an empty value"));
  EXPECT_THAT(ErrorOf("learning_rate=0.1,,0.2"), HasSubstr("an empty value"));
  EXPECT_THAT(ErrorOf("x=log:1e-3:1e-1"), HasSubstr("log:A:B:N"));
  EXPECT_THAT(ErrorOf("x=lin:0:1:0"), HasSubstr("N >= 1"));
  EXPECT_THAT(ErrorOf("x=lin:0:1:2.5"), HasSubstr("lin:A:B:N"));
  EXPECT_THAT(ErrorOf("x=lin:a:1:2"), HasSubstr("lin:A:B:N"));
  EXPECT_THAT(ErrorOf("x=log:0:1:3"), HasSubstr("nonzero and of one sign"));
  EXPECT_THAT(ErrorOf("x=log:-1:1:3"), HasSubstr("nonzero and of one sign"));
  EXPECT_THAT(ErrorOf("x=0.1,0.2,0.1"), HasSubstr("the value 0.1 twice"));
  EXPECT_THAT(ErrorOf("x=0.01,log:0.01:1:3"), HasSubstr("the value 0.01 twice"));
  EXPECT_THAT(ErrorOf("x=1,2,,"), HasSubstr("--grid=x=1,2,,"));
}

TEST(GridTest, CombinationsAreNestedLoopsWithTheFirstAxisOutermost) {
  absl::StatusOr<Grid> grid = Grid::Make({{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}});
  ASSERT_TRUE(grid.ok()) << grid.status();
  ASSERT_EQ(grid->size(), 6);
  std::vector<std::vector<std::string>> combinations;
  for (int64_t c = 0; c < grid->size(); ++c) combinations.push_back(grid->Combination(c));
  EXPECT_THAT(combinations,
              ElementsAre(ElementsAre("1", "x"), ElementsAre("1", "y"), ElementsAre("1", "z"),
                          ElementsAre("2", "x"), ElementsAre("2", "y"), ElementsAre("2", "z")));
}

TEST(GridTest, NoAxesIsOneCombinationOfTheFixedSettings) {
  absl::StatusOr<Grid> grid = Grid::Make({});
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->size(), 1);
  EXPECT_TRUE(grid->Combination(0).empty());
}

TEST(GridTest, AHyperparameterInTwoFlagsIsAnError) {
  absl::StatusOr<Grid> grid = Grid::Make({{"a", {"1"}}, {"a", {"2"}}});
  EXPECT_EQ(grid.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(grid.status().message()), HasSubstr("a is given twice"));
}

TEST(SweepPlanTest, EveryCombinationRunsWithEverySeedUnderANameThatSaysWhat) {
  absl::StatusOr<Grid> grid = Grid::Make({{"lr", {"0.1", "0.5"}}, {"gamma", {"0.9"}}});
  ASSERT_TRUE(grid.ok());
  absl::StatusOr<std::vector<PlannedRun>> runs = PlanRuns(*grid, 2, 7);
  ASSERT_TRUE(runs.ok()) << runs.status();
  ASSERT_EQ(runs->size(), 4u);
  std::vector<std::string> names;
  for (const PlannedRun& run : *runs) names.push_back(run.name);
  EXPECT_THAT(names, ElementsAre("lr=0.1,gamma=0.9,seed=7", "lr=0.1,gamma=0.9,seed=8",
                                 "lr=0.5,gamma=0.9,seed=7", "lr=0.5,gamma=0.9,seed=8"));
  EXPECT_EQ((*runs)[3].combination, 1);
  EXPECT_THAT((*runs)[3].values, ElementsAre("0.5", "0.9"));
  EXPECT_EQ((*runs)[3].seed, 8u);
}

TEST(SweepPlanTest, NamesAreSafeAsDirectories) {
  absl::StatusOr<Grid> grid = Grid::Make({{"policy", {"a/b c"}}});
  ASSERT_TRUE(grid.ok());
  absl::StatusOr<std::vector<PlannedRun>> runs = PlanRuns(*grid, 1, 0);
  ASSERT_TRUE(runs.ok()) << runs.status();
  EXPECT_EQ((*runs)[0].name, "policy=a_b_c,seed=0");
  EXPECT_EQ((*runs)[0].values[0], "a/b c");  // The agent still gets the value itself.
}

TEST(SweepPlanTest, NamesThatCollideOnceMadeSafeAreAnError) {
  absl::StatusOr<Grid> grid = Grid::Make({{"policy", {"a/b", "a b"}}});
  ASSERT_TRUE(grid.ok());
  absl::StatusOr<std::vector<PlannedRun>> runs = PlanRuns(*grid, 1, 0);
  EXPECT_EQ(runs.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(runs.status().message()), HasSubstr("policy=a_b,seed=0"));
}

TEST(SweepPlanTest, ASweepNeedsASeed) {
  absl::StatusOr<Grid> grid = Grid::Make({});
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(PlanRuns(*grid, 0, 0).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gymrpc::sweep
