// What gymrpc-sweep records and resumes from: CSV fields quoted as Python's csv module reads
// them, DIR/runs.csv kept across invocations (finished runs kept as they were, failed ones and a
// line cut by a kill dropped, another sweep's file refused), and the combinations' figures.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "rl/sweep/combinations.h"
#include "rl/sweep/csv_fields.h"
#include "rl/sweep/runs_csv.h"
#include "tests/log_files.h"
#include "tests/scratch_dir.h"

namespace gymrpc::sweep {
namespace {

using ::testing::DoubleEq;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Optional;

TEST(CsvFieldsTest, FieldsWithCommasOrQuotesAreQuotedAndReadBack) {
  const std::vector<std::string> fields = {"plain", "a,b", "say \"hi\"", "", "two\nlines"};
  const std::string line = JoinCsvFields(fields);
  EXPECT_EQ(line, "plain,\"a,b\",\"say \"\"hi\"\"\",,two lines");
  EXPECT_THAT(SplitCsvFields(line),
              Optional(ElementsAre("plain", "a,b", "say \"hi\"", "", "two lines")));
}

TEST(CsvFieldsTest, AnUnclosedQuoteIsNotALine) {
  EXPECT_EQ(SplitCsvFields("a,\"b,c"), std::nullopt);
  EXPECT_EQ(SplitCsvFields("a,\"b\"c"), std::nullopt);
}

RunRecord Finished(const std::string& run, double mean, double max) {
  RunRecord record;
  record.run = run;
  record.values = {"0.5", "x,y"};
  record.seed = 3;
  record.ok = true;
  record.eval_mean_return = mean;
  record.eval_max_return = max;
  record.eval_min_return = -1.25;
  record.eval_std_return = 0.5;
  record.eval_mean_length = 200;
  record.best_eval_mean_return = 7.5;
  record.best_eval_step = 1000;
  record.episodes = 30;
  record.steps = 6000;
  record.wall_seconds = 1.5;
  record.server = "127.0.0.1:1";
  record.finished_at = "2024-01-01T00:00:00Z";
  return record;
}

RunRecord Failed(const std::string& run) {
  RunRecord record;
  record.run = run;
  record.values = {"-1", "z"};
  record.message = "INVALID_ARGUMENT: hyperparameter --learning_rate=-1: expected \"[0, 1]\"";
  return record;
}

const std::vector<std::string> kAxes = {"learning_rate", "hidden"};

TEST(RunsCsvTest, FinishedRunsAreKeptAsTheyWereAndFailedOnesDropped) {
  const testing::ScratchDir scratch("sweep_runs_csv_keep");
  const std::string path = scratch.Path("runs.csv");
  {
    absl::StatusOr<std::unique_ptr<RunsCsv>> file = RunsCsv::Open(path, kAxes);
    ASSERT_TRUE(file.ok()) << file.status();
    EXPECT_TRUE((*file)->finished().empty());
    ASSERT_TRUE((*file)->Append(Finished("a", 2.5, 4)).ok());
    ASSERT_TRUE((*file)->Append(Failed("b")).ok());
    ASSERT_TRUE((*file)->Append(Finished("c", -3, 1)).ok());
  }
  const std::vector<std::string> rows = testing::DataRows(path);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_THAT(testing::ReadFile(path),
              HasSubstr("run,learning_rate,hidden,seed,status,eval_mean_return,eval_max_return"));

  absl::StatusOr<std::unique_ptr<RunsCsv>> reopened = RunsCsv::Open(path, kAxes);
  ASSERT_TRUE(reopened.ok()) << reopened.status();
  EXPECT_EQ((*reopened)->dropped_failed(), 1);
  EXPECT_EQ((*reopened)->dropped_broken(), 0);
  const auto& finished = (*reopened)->finished();
  ASSERT_EQ(finished.size(), 2u);
  const RunRecord& a = finished.at("a");
  EXPECT_THAT(a.values, ElementsAre("0.5", "x,y"));
  EXPECT_EQ(a.seed, 3u);
  EXPECT_EQ(a.eval_mean_return, 2.5);
  EXPECT_EQ(a.eval_max_return, 4);
  EXPECT_EQ(a.eval_min_return, -1.25);
  EXPECT_THAT(a.best_eval_mean_return, Optional(DoubleEq(7.5)));
  EXPECT_EQ(a.best_eval_step, 1000);
  EXPECT_EQ(a.steps, 6000);
  EXPECT_EQ(a.server, "127.0.0.1:1");
  // The kept rows are the very lines written; the failed run's is gone.
  EXPECT_THAT(testing::DataRows(path), ElementsAre(rows[0], rows[2]));
}

TEST(RunsCsvTest, ALineAKillCutShortIsDropped) {
  const testing::ScratchDir scratch("sweep_runs_csv_cut");
  const std::string path = scratch.Path("runs.csv");
  {
    absl::StatusOr<std::unique_ptr<RunsCsv>> file = RunsCsv::Open(path, kAxes);
    ASSERT_TRUE(file.ok()) << file.status();
    ASSERT_TRUE((*file)->Append(Finished("a", 1, 1)).ok());
  }
  const std::string whole = testing::ReadFile(path);
  std::ofstream(path, std::ios::app) << "\"b,half a row";
  absl::StatusOr<std::unique_ptr<RunsCsv>> reopened = RunsCsv::Open(path, kAxes);
  ASSERT_TRUE(reopened.ok()) << reopened.status();
  EXPECT_EQ((*reopened)->dropped_broken(), 1);
  EXPECT_EQ((*reopened)->finished().size(), 1u);
  EXPECT_EQ(testing::ReadFile(path), whole);
  ASSERT_TRUE((*reopened)->Append(Finished("b", 2, 2)).ok());
  EXPECT_EQ(testing::DataRows(path).size(), 2u);
}

TEST(RunsCsvTest, AnotherSweepsFileIsRefused) {
  const testing::ScratchDir scratch("sweep_runs_csv_other");
  const std::string path = scratch.Path("runs.csv");
  ASSERT_TRUE(RunsCsv::Open(path, kAxes).ok());
  absl::StatusOr<std::unique_ptr<RunsCsv>> other = RunsCsv::Open(path, {"discount"});
  EXPECT_EQ(other.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_THAT(std::string(other.status().message()), HasSubstr("another sweep's runs"));
}

TEST(CombinationsTest, FiguresAreAveragedOverTheFinishedSeedsOfEachCombination) {
  absl::StatusOr<Grid> grid = Grid::Make({{"lr", {"0.1", "0.5", "-1"}}});
  ASSERT_TRUE(grid.ok());
  absl::StatusOr<std::vector<PlannedRun>> runs = PlanRuns(*grid, 2, 0);
  ASSERT_TRUE(runs.ok());
  std::map<std::string, RunRecord> records;
  records["lr=0.1,seed=0"] = Finished("lr=0.1,seed=0", 10, 20);
  records["lr=0.1,seed=1"] = Finished("lr=0.1,seed=1", 30, 40);
  records["lr=0.5,seed=0"] = Finished("lr=0.5,seed=0", 50, 60);
  records["lr=0.5,seed=1"] = Failed("lr=0.5,seed=1");
  records["lr=-1,seed=0"] = Failed("lr=-1,seed=0");
  // lr=-1,seed=1 has no record yet.
  const std::vector<CombinationFigures> figures = FiguresOfCombinations(*grid, *runs, records);
  ASSERT_EQ(figures.size(), 3u);
  EXPECT_EQ(figures[0].finished, 2);
  EXPECT_THAT(figures[0].eval_mean_return, Optional(DoubleEq(20)));
  EXPECT_THAT(figures[0].eval_max_return, Optional(DoubleEq(30)));
  EXPECT_EQ(figures[1].finished, 1);
  EXPECT_EQ(figures[1].failed, 1);
  EXPECT_THAT(figures[1].eval_mean_return, Optional(DoubleEq(50)));
  EXPECT_EQ(figures[2].finished, 0);
  EXPECT_EQ(figures[2].failed, 1);
  EXPECT_EQ(figures[2].eval_mean_return, std::nullopt);
  EXPECT_THAT(BestCombination(figures), Optional(1u));

  EXPECT_THAT(Ratio(figures[0].eval_mean_return, 40), Optional(DoubleEq(0.5)));
  EXPECT_EQ(Ratio(figures[2].eval_mean_return, 40), std::nullopt);
  EXPECT_EQ(Ratio(figures[0].eval_mean_return, 0), std::nullopt);
}

}  // namespace
}  // namespace gymrpc::sweep
