// gymrpc-sweep as a user runs it, against the real server: a small Q-learning grid on Taxi-v3
// with one invalid value, whose runs.csv, run directories, combinations and heatmaps must agree
// with each other; the same command again running only what is missing; a sweep killed midway
// finishing on the next invocation without running a finished run twice; an unknown
// hyperparameter stopping the sweep before any run; and the PID baseline evaluated on the runs'
// own evaluation episodes.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "rl/sweep/csv_fields.h"
#include "tests/integration/child_process.h"
#include "tests/integration/start_server.h"
#include "tests/log_files.h"
#include "tests/scratch_dir.h"

namespace gymrpc::sweep {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using Row = std::map<std::string, std::string>;

// Field `name` of `row`; a failure (and "") when the row has none.
std::string Field(const Row& row, const std::string& name) {
  auto it = row.find(name);
  if (it != row.end()) return it->second;
  ADD_FAILURE() << "no field " << name;
  return "";
}

// A CSV file as rows of named fields (quoted fields unquoted), and its lines as written.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> lines;
};

Csv ReadCsv(const std::string& path) {
  Csv csv;
  std::vector<std::string> lines = absl::StrSplit(testing::ReadFile(path), '\n', absl::SkipEmpty());
  if (lines.empty()) return csv;
  csv.header = SplitCsvFields(lines[0]).value_or(std::vector<std::string>{});
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields =
        SplitCsvFields(lines[i]).value_or(std::vector<std::string>{});
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < csv.header.size() && c < fields.size(); ++c) {
      row[csv.header[c]] = fields[c];
    }
    csv.rows.push_back(std::move(row));
    csv.lines.push_back(lines[i]);
  }
  return csv;
}

double Number(const std::string& text) {
  double value = NAN;
  return absl::SimpleAtod(text, &value) ? value : NAN;
}

// The rows of runs.csv by run name.
std::map<std::string, std::map<std::string, std::string>> RunsByName(const Csv& runs) {
  std::map<std::string, std::map<std::string, std::string>> by_name;
  for (const auto& row : runs.rows) by_name[Field(row, "run")] = row;
  return by_name;
}

struct Exit {
  int code = -1000;
  std::string out;
  std::string err;
};

class Sweep {
 public:
  // Starts gymrpc-sweep with `flags`, its output to files in `dir`.
  Sweep(const std::vector<std::string>& flags, const std::filesystem::path& dir)
      : out_((dir / "sweep.out").string()), err_((dir / "sweep.err").string()) {
    std::vector<std::string> args = {GYMRPC_SWEEP_PATH};
    args.insert(args.end(), flags.begin(), flags.end());
    const int out = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int err = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    pid_ = out < 0 || err < 0 ? -1 : testing::SpawnChild(args, out, err);
    if (out >= 0) close(out);
    if (err >= 0) close(err);
  }
  pid_t pid() const { return pid_; }

  // Waits up to two minutes for the end (then kills it: code -1000).
  Exit Wait() {
    Exit exit;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    int status = 0;
    while (pid_ > 0 && std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exit.code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        pid_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
    exit.out = testing::ReadFile(out_);
    exit.err = testing::ReadFile(err_);
    return exit;
  }

 private:
  std::string out_;
  std::string err_;
  pid_t pid_ = -1;
};

Exit RunSweep(const std::vector<std::string>& flags, const std::filesystem::path& dir) {
  return Sweep(flags, dir).Wait();
}

// A PNG file's width and height from its IHDR chunk; {0, 0} when it is not a PNG.
std::pair<uint32_t, uint32_t> PngSize(const std::string& path) {
  const std::string bytes = testing::ReadFile(path);
  if (bytes.size() < 24 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 ||
      bytes.compare(12, 4, "IHDR") != 0) {
    return {0, 0};
  }
  const auto big_endian = [&bytes](size_t at) {
    uint32_t value = 0;
    for (size_t i = 0; i < 4; ++i) value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
    return value;
  };
  return {big_endian(16), big_endian(20)};
}

std::vector<std::string> TaxiFlags(const std::string& server, const std::string& out) {
  return {"--server=" + server,
          "--env=Taxi-v3",
          "--agent=q_learning",
          "--grid=learning_rate=0.5,0.9,-1",  // -1: a value the agent refuses.
          "--grid=discount=0.9,0.99",
          "--seeds=2",
          "--episodes=30",
          "--eval_episodes=2",
          "--parallel=2",
          "--progress=off",
          "--out=" + out};
}

// Every combination's figures in combinations.csv are the means over its finished seeds of
// runs.csv's.
void ExpectCombinationsAverageTheRuns(const Csv& combinations, const Csv& runs) {
  for (const auto& combination : combinations.rows) {
    double max_sum = 0.0;
    double mean_sum = 0.0;
    int finished = 0;
    for (const auto& run : runs.rows) {
      if (Field(run, "learning_rate") != Field(combination, "learning_rate") ||
          Field(run, "discount") != Field(combination, "discount") ||
          Field(run, "status") != "ok") {
        continue;
      }
      max_sum += Number(Field(run, "eval_max_return"));
      mean_sum += Number(Field(run, "eval_mean_return"));
      ++finished;
    }
    EXPECT_EQ(Field(combination, "finished"), absl::StrCat(finished));
    if (finished == 0) {
      EXPECT_EQ(Field(combination, "eval_mean_return"), "");
      continue;
    }
    EXPECT_NEAR(Number(Field(combination, "eval_max_return")), max_sum / finished, 1e-6);
    EXPECT_NEAR(Number(Field(combination, "eval_mean_return")), mean_sum / finished, 1e-6);
  }
}

// The heatmap's PNG is a picture and its numbers are combinations.csv's, one cell per
// combination and figure.
void ExpectHeatmap(const std::string& dir, const std::string& stem, const Csv& combinations,
                   const std::vector<std::string>& statistics, const std::string& y,
                   const std::string& x) {
  const auto [width, height] = PngSize(dir + "/" + stem + ".png");
  EXPECT_GT(width, 200u) << stem;
  EXPECT_GT(height, 150u) << stem;
  const Csv cells = ReadCsv(dir + "/" + stem + ".csv");
  ASSERT_EQ(cells.rows.size(), statistics.size() * combinations.rows.size()) << stem;
  const std::map<std::string, std::string> columns = {{"max", "eval_max_return"},
                                                      {"mean", "eval_mean_return"},
                                                      {"max_ratio", "eval_max_return_ratio"},
                                                      {"mean_ratio", "eval_mean_return_ratio"}};
  for (const std::string& statistic : statistics) {
    for (const auto& combination : combinations.rows) {
      int matches = 0;
      for (const auto& cell : cells.rows) {
        if (Field(cell, "statistic") != statistic || Field(cell, "y") != Field(combination, y) ||
            (!x.empty() && Field(cell, "x") != Field(combination, x))) {
          continue;
        }
        ++matches;
        const std::string expected = Field(combination, columns.at(statistic));
        if (expected.empty()) {
          EXPECT_EQ(Field(cell, "value"), "") << statistic;
        } else {
          EXPECT_NEAR(Number(Field(cell, "value")), Number(expected), 1e-6) << statistic;
        }
      }
      EXPECT_EQ(matches, 1) << stem << " " << statistic;
    }
  }
}

TEST(SweepTest, ASweepRecordsEveryRunDrawsItsHeatmapsAndResumesOnlyWhatIsMissing) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  std::unique_ptr<testing::ServerProcess> second_server = testing::StartServerOrFail();
  ASSERT_TRUE(server && second_server);
  const testing::ScratchDir scratch("gymrpc_sweep_taxi");
  const std::string out = scratch.Path("sweep");
  const std::vector<std::string> flags =
      TaxiFlags(server->target() + "," + second_server->target(), out);

  const Exit first = RunSweep(flags, scratch.dir());
  EXPECT_EQ(first.code, 3) << first.err;  // Some runs failed; the sweep went on.
  EXPECT_THAT(first.out, HasSubstr("ran 12 runs (4 failed), 0 had finished before")) << first.err;

  const Csv runs = ReadCsv(out + "/runs.csv");
  ASSERT_EQ(runs.rows.size(), 12u) << first.err;
  int ok = 0;
  for (const auto& run : runs.rows) {
    const std::string dir = out + "/runs/" + Field(run, "run");
    if (Field(run, "learning_rate") == "-1") {
      EXPECT_EQ(Field(run, "status"), "failed");
      EXPECT_THAT(Field(run, "message"), HasSubstr("learning_rate=-1"));
      continue;
    }
    ASSERT_EQ(Field(run, "status"), "ok") << Field(run, "message");
    ++ok;
    EXPECT_EQ(Field(run, "run"),
              absl::StrCat("learning_rate=", Field(run, "learning_rate"),
                           ",discount=", Field(run, "discount"), ",seed=", Field(run, "seed")));
    EXPECT_EQ(Field(run, "episodes"), "30");
    EXPECT_EQ(testing::DataRows(dir + "/episodes.csv").size(), 30u) << dir;
    EXPECT_TRUE(std::filesystem::exists(dir + "/policy")) << dir;
    // No --eval_every: gymrpc-train's default cadence, every ceil(30 / 20) = 2 episodes, keeping
    // the best evaluated policy.
    const Csv evaluations = ReadCsv(dir + "/eval.csv");
    ASSERT_EQ(evaluations.rows.size(), 15u) << dir;
    EXPECT_EQ(Field(evaluations.rows[0], "episode"), "2");
    EXPECT_EQ(Field(evaluations.rows[14], "episode"), "30");
    EXPECT_TRUE(std::filesystem::exists(dir + "/best_policy")) << dir;
    EXPECT_NE(Field(run, "best_eval_step"), "") << dir;
    // The row's figures are those of the episodes of final_eval.csv.
    const Csv evaluation = ReadCsv(dir + "/final_eval.csv");
    ASSERT_EQ(evaluation.rows.size(), 2u) << dir;
    EXPECT_EQ(Field(evaluation.rows[0], "seed"), "2000000");
    const double a = Number(Field(evaluation.rows[0], "return"));
    const double b = Number(Field(evaluation.rows[1], "return"));
    EXPECT_NEAR(Number(Field(run, "eval_mean_return")), (a + b) / 2, 1e-6);
    EXPECT_NEAR(Number(Field(run, "eval_max_return")), std::max(a, b), 1e-6);
  }
  EXPECT_EQ(ok, 8);
  // The cadence the runs got is among the settings a resumed sweep must share.
  EXPECT_THAT(testing::ReadFile(out + "/settings.txt"), HasSubstr("\neval_every=2\n"));
  std::map<std::string, int> runs_per_server;  // Round-robin: 6 each.
  for (const auto& run : runs.rows) ++runs_per_server[Field(run, "server")];
  EXPECT_EQ(runs_per_server[server->target()], 6);
  EXPECT_EQ(runs_per_server[second_server->target()], 6);
  const Csv combinations = ReadCsv(out + "/combinations.csv");
  ASSERT_EQ(combinations.rows.size(), 6u);
  ExpectCombinationsAverageTheRuns(combinations, runs);
  ExpectHeatmap(out, "heatmap_learning_rate_by_discount", combinations, {"max", "mean"},
                "learning_rate", "discount");
  const std::string summary = testing::ReadFile(out + "/summary.md");
  EXPECT_THAT(summary, HasSubstr("## Best combination"));
  EXPECT_THAT(summary, HasSubstr("`learning_rate=-1,discount=0.99,seed=1`"));
  EXPECT_THAT(summary, HasSubstr("![heatmap_learning_rate_by_discount.png]"));

  // Forget one finished run's row (its directory says it finished: it is evaluated again from
  // its last checkpoint), and another's row and directory (it trains again), then run the same
  // command, with a saved policy as the baseline.
  const std::string kept_dir = "learning_rate=0.5,discount=0.9,seed=0";
  const std::string retrained = "learning_rate=0.9,discount=0.99,seed=1";
  std::vector<std::string> untouched;
  {
    std::ofstream rewrite(out + "/runs.csv", std::ios::trunc);
    rewrite << JoinCsvFields(runs.header) << "\n";
    for (size_t i = 0; i < runs.rows.size(); ++i) {
      const std::string& name = Field(runs.rows[i], "run");
      if (name == kept_dir || name == retrained) continue;
      rewrite << runs.lines[i] << "\n";
      if (Field(runs.rows[i], "status") == "ok") untouched.push_back(runs.lines[i]);
    }
  }
  std::filesystem::remove_all(out + "/runs/" + retrained);
  std::vector<std::string> with_baseline = flags;
  const std::string policy = out + "/runs/" + kept_dir + "/policy";
  with_baseline.push_back("--baseline=" + policy);

  const Exit second = RunSweep(with_baseline, scratch.dir());
  EXPECT_EQ(second.code, 3) << second.err;
  // The two forgotten runs and the 4 failed ones, which are always tried again.
  EXPECT_THAT(second.out, HasSubstr("ran 6 runs (4 failed), 6 had finished before")) << second.err;
  const Csv resumed = ReadCsv(out + "/runs.csv");
  ASSERT_EQ(resumed.rows.size(), 12u);
  for (const std::string& line : untouched) {
    EXPECT_EQ(std::count(resumed.lines.begin(), resumed.lines.end(), line), 1) << line;
  }
  // Training and evaluation are seeded: both runs come back with their figures.
  const auto before = RunsByName(runs);
  const auto after = RunsByName(resumed);
  for (const std::string& name : {kept_dir, retrained}) {
    ASSERT_TRUE(before.contains(name) && after.contains(name)) << name;
    for (const char* column : {"status", "episodes", "steps", "eval_mean_return", "eval_max_return",
                               "eval_min_return"}) {
      EXPECT_EQ(Field(after.at(name), column), Field(before.at(name), column))
          << name << " " << column;
    }
  }
  EXPECT_EQ(testing::DataRows(out + "/runs/" + retrained + "/episodes.csv").size(), 30u);

  // The baseline is the policy of run `kept_dir` (seed 0), played on the same episodes.
  const Csv baseline = ReadCsv(out + "/baseline.csv");
  ASSERT_EQ(baseline.rows.size(), 1u);
  EXPECT_EQ(Field(baseline.rows[0], "baseline"), policy);
  EXPECT_EQ(Field(baseline.rows[0], "episodes"), "2");
  EXPECT_EQ(Number(Field(baseline.rows[0], "eval_mean_return")),
            Number(Field(after.at(kept_dir), "eval_mean_return")));
  const Csv ratios = ReadCsv(out + "/combinations.csv");
  ASSERT_EQ(ratios.rows.size(), 6u);
  for (const auto& combination : ratios.rows) {
    if (Field(combination, "finished") == "0") continue;
    EXPECT_NEAR(Number(Field(combination, "eval_mean_return_ratio")),
                Number(Field(combination, "eval_mean_return")) /
                    Number(Field(baseline.rows[0], "eval_mean_return")),
                1e-6);
    EXPECT_NEAR(Number(Field(combination, "eval_max_return_ratio")),
                Number(Field(combination, "eval_max_return")) /
                    Number(Field(baseline.rows[0], "eval_max_return")),
                1e-6);
  }
  ExpectHeatmap(out, "heatmap_learning_rate_by_discount", ratios,
                {"max", "mean", "max_ratio", "mean_ratio"}, "learning_rate", "discount");
  EXPECT_THAT(testing::ReadFile(out + "/summary.md"), HasSubstr("- baseline `" + policy));
}

TEST(SweepTest, AKilledSweepFinishesOnTheNextInvocationWithoutRunningARunTwice) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_TRUE(server);
  const testing::ScratchDir scratch("gymrpc_sweep_killed");
  const std::string out = scratch.Path("sweep");
  const std::vector<std::string> flags = {"--server=" + server->target(),
                                          "--env=Taxi-v3",
                                          "--agent=q_learning",
                                          "--grid=learning_rate=lin:0.2:0.8:4",
                                          "--grid=discount=0.9,0.99",
                                          "--episodes=60",
                                          "--eval_episodes=1",
                                          "--checkpoint_every=1000",
                                          "--parallel=1",
                                          "--plot=false",
                                          "--progress=off",
                                          "--out=" + out};
  Sweep killed(flags, scratch.dir());
  ASSERT_GT(killed.pid(), 0);
  // Kill it once two runs are recorded, in the middle of the third.
  std::vector<std::string> recorded;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (recorded.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const std::string text = testing::ReadFile(out + "/runs.csv");
    recorded = absl::StrSplit(text.substr(0, text.rfind('\n') + 1), '\n', absl::SkipEmpty());
    if (!recorded.empty()) recorded.erase(recorded.begin());  // The header.
  }
  kill(killed.pid(), SIGKILL);
  const Exit end = killed.Wait();
  ASSERT_EQ(end.code, -SIGKILL) << "the sweep ended before it was killed\n" << end.err;
  const std::string text = testing::ReadFile(out + "/runs.csv");
  recorded = absl::StrSplit(text.substr(0, text.rfind('\n') + 1), '\n', absl::SkipEmpty());
  recorded.erase(recorded.begin());
  ASSERT_GE(recorded.size(), 2u);
  ASSERT_LT(recorded.size(), 8u);

  const Exit resumed = RunSweep(flags, scratch.dir());
  EXPECT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr(absl::StrCat("ran ", 8 - recorded.size(), " runs (0 failed), ",
                                                  recorded.size(), " had finished before")))
      << resumed.err;
  const Csv runs = ReadCsv(out + "/runs.csv");
  ASSERT_EQ(runs.rows.size(), 8u);
  for (size_t i = 0; i < recorded.size(); ++i) EXPECT_EQ(runs.lines[i], recorded[i]);
  for (const auto& run : runs.rows) {
    EXPECT_EQ(Field(run, "status"), "ok") << Field(run, "message");
    EXPECT_EQ(Field(run, "episodes"), "60");
    // Every episode once, in order: the run cut by the kill went on from its checkpoint.
    const std::vector<std::string> episodes =
        testing::DataRows(out + "/runs/" + Field(run, "run") + "/episodes.csv");
    ASSERT_EQ(episodes.size(), 60u) << Field(run, "run");
    for (size_t e = 0; e < episodes.size(); ++e) {
      ASSERT_EQ(testing::CsvField(episodes[e], 0), absl::StrCat(e + 1)) << Field(run, "run");
    }
  }
  EXPECT_THAT(resumed.err, Not(HasSubstr("FAILED")));
}

TEST(SweepTest, AnUnknownHyperparameterStopsTheSweepBeforeAnyRun) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_TRUE(server);
  const testing::ScratchDir scratch("gymrpc_sweep_unknown");
  const std::vector<std::string> common = {"--server=" + server->target(), "--env=Taxi-v3",
                                           "--agent=q_learning", "--episodes=5",
                                           "--out=" + scratch.Path("sweep")};
  std::vector<std::string> typo_in_grid = common;
  typo_in_grid.push_back("--grid=learnig_rate=0.1,0.5");
  const Exit grid = RunSweep(typo_in_grid, scratch.dir());
  EXPECT_EQ(grid.code, 1);
  EXPECT_THAT(grid.err, HasSubstr("--grid=learnig_rate=...: unknown hyperparameter"));
  EXPECT_THAT(grid.err, HasSubstr("epsilon_decay, epsilon_decay_episodes"));  // What it takes.
  EXPECT_THAT(grid.err, HasSubstr("learning_rate_decay"));

  std::vector<std::string> typo_fixed = common;
  typo_fixed.insert(typo_fixed.end(), {"--grid=learning_rate=0.1,0.5", "--discont=0.9"});
  const Exit fixed = RunSweep(typo_fixed, scratch.dir());
  EXPECT_EQ(fixed.code, 1);
  EXPECT_THAT(fixed.err, HasSubstr("unknown hyperparameter --discont"));
  EXPECT_FALSE(std::filesystem::exists(scratch.Path("sweep/runs.csv")));
}

TEST(SweepTest, ThePidBaselineIsEvaluatedOnTheRunsEvaluationEpisodes) {
  std::unique_ptr<testing::ServerProcess> server = testing::StartServerOrFail();
  ASSERT_TRUE(server);
  const testing::ScratchDir scratch("gymrpc_sweep_pid");
  const std::string out = scratch.Path("sweep");
  const Exit sweep = RunSweep(
      {"--server=" + server->target(), "--env=PendulumCart-v0", "--env_kwargs=mode=residual",
       "--agent=q_learning", "--observation_bins=3", "--action_levels=3",
       "--grid=learning_rate=0.1,0.5", "--episodes=2", "--max_episode_steps=20",
       "--eval_episodes=2", "--baseline=pid", "--progress=off", "--out=" + out},
      scratch.dir());
  ASSERT_EQ(sweep.code, 0) << sweep.err;
  const Csv baseline = ReadCsv(out + "/baseline.csv");
  ASSERT_EQ(baseline.rows.size(), 1u);
  EXPECT_EQ(Field(baseline.rows[0], "baseline"), "pid");
  // The PID holds the pole for the whole of these 20-step episodes.
  const Csv pid = ReadCsv(out + "/runs/baseline/final_eval.csv");
  ASSERT_EQ(pid.rows.size(), 2u);
  for (const auto& episode : pid.rows) EXPECT_EQ(Field(episode, "length"), "20");
  EXPECT_NEAR(Number(Field(baseline.rows[0], "eval_mean_return")),
              (Number(Field(pid.rows[0], "return")) + Number(Field(pid.rows[1], "return"))) / 2,
              1e-9);
  const Csv runs = ReadCsv(out + "/runs.csv");
  ASSERT_EQ(runs.rows.size(), 2u);
  for (const auto& run : runs.rows) {
    const Csv evaluation = ReadCsv(out + "/runs/" + Field(run, "run") + "/final_eval.csv");
    ASSERT_EQ(evaluation.rows.size(), 2u);
    for (size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(Field(evaluation.rows[k], "seed"), Field(pid.rows[k], "seed"));
    }
  }
  const Csv combinations = ReadCsv(out + "/combinations.csv");
  ASSERT_EQ(combinations.rows.size(), 2u);
  for (const auto& combination : combinations.rows) {
    EXPECT_NEAR(Number(Field(combination, "eval_mean_return_ratio")),
                Number(Field(combination, "eval_mean_return")) /
                    Number(Field(baseline.rows[0], "eval_mean_return")),
                1e-6);
  }
  // One swept hyperparameter: one column of cells per figure.
  ExpectHeatmap(out, "heatmap_learning_rate", combinations,
                {"max", "mean", "max_ratio", "mean_ratio"}, "learning_rate", "");
  EXPECT_THAT(testing::ReadFile(out + "/summary.md"), HasSubstr("- baseline `pid`: mean return"));
}

}  // namespace
}  // namespace gymrpc::sweep
