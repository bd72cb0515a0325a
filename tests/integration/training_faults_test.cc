// gymrpc-train through faults, as real processes: a server killed and restarted mid-run costs
// the trainer the episode in flight but not the run, which finishes its step budget; and a
// trainer killed with SIGKILL and started again with --resume goes on from its last
// checkpoint's counts and logs instead of starting over at step 0.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "rl/train/checkpoint.h"
#include "tests/integration/child_process.h"
#include "tests/integration/server_process.h"
#include "tests/log_files.h"
#include "tests/scratch_dir.h"

namespace gymrpc::train {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kBudget = 30'000;

// Column `column` of a CSV row, as a whole number (-1 if it is not one).
int64_t IntColumn(const std::string& row, int column) {
  int64_t value = -1;
  return absl::SimpleAtoi(testing::CsvField(row, column), &value) ? value : -1;
}

// Starts gymrpc-train with `flags`, its stdout and stderr to files; its pid, or -1.
pid_t StartTrainer(const std::vector<std::string>& flags, const std::string& stdout_path,
                   const std::string& stderr_path) {
  std::vector<std::string> args = {GYMRPC_TRAIN_PATH};
  args.insert(args.end(), flags.begin(), flags.end());
  const int out = open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const pid_t pid = out < 0 || err < 0 ? -1 : testing::SpawnChild(args, out, err);
  if (out >= 0) close(out);
  if (err >= 0) close(err);
  return pid;
}

// How long a trainer of these tests may take to finish.
constexpr std::chrono::minutes kTrainerTimeout(2);

// Waits up to a minute for the checkpoint in `dir` to count at least `steps`.
absl::StatusOr<Checkpoint> WaitForCheckpoint(const std::string& dir, int64_t steps) {
  absl::StatusOr<Checkpoint> checkpoint = absl::NotFoundError("no checkpoint yet");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (std::chrono::steady_clock::now() < deadline) {
    checkpoint = ReadCheckpoint(dir);
    if (checkpoint.ok() && checkpoint->steps >= steps) return checkpoint;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return checkpoint.ok() ? absl::DeadlineExceededError(
                               absl::StrCat("the checkpoint stayed at step ", checkpoint->steps))
                         : checkpoint.status();
}

// Tabular Q-learning on Taxi-v3: thousands of steps a second, so the budget takes seconds.
std::vector<std::string> TrainerFlags(const std::string& target, const std::string& out) {
  return {"--server=" + target,
          "--env=Taxi-v3",
          "--agent=q_learning",
          absl::StrCat("--steps=", kBudget),
          "--checkpoint_every=1000",
          "--eval_every=5000",
          "--eval_episodes=2",
          "--progress=off",
          "--out=" + out};
}

// Every episode once, in order, with the steps counted on from row to row.
void ExpectContinuousEpisodes(const std::vector<std::string>& rows) {
  int64_t last_steps = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(IntColumn(rows[i], 0), static_cast<int64_t>(i + 1)) << rows[i];
    const int64_t steps = IntColumn(rows[i], 1);
    ASSERT_GT(steps, last_steps) << rows[i];
    ASSERT_LE(steps, kBudget) << rows[i];
    last_steps = steps;
  }
}

// One environment (Train), and 4 copies on a vector environment (TrainVector).
class ServerRestartTest : public ::testing::TestWithParam<int> {};

TEST_P(ServerRestartTest, ARunWhoseServerRestartsFinishesItsBudget) {
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> started = testing::ServerProcess::Start();
  ASSERT_TRUE(started.ok()) << started.status();
  std::unique_ptr<testing::ServerProcess> server = *std::move(started);
  const testing::ScratchDir scratch("gymrpc_training_faults_restart");
  const std::string out = scratch.Path("run");
  std::vector<std::string> flags = TrainerFlags(server->target(), out);
  if (GetParam() > 0) flags.push_back(absl::StrCat("--num_envs=", GetParam()));
  const pid_t trainer = StartTrainer(flags, scratch.Path("stdout"), scratch.Path("stderr"));
  ASSERT_GT(trainer, 0);
  absl::StatusOr<Checkpoint> training = WaitForCheckpoint(out, 2'000);
  ASSERT_TRUE(training.ok()) << training.status() << "\n"
                             << testing::ReadFile(scratch.Path("stderr"));
  ASSERT_LT(training->steps, kBudget) << "the run ended before the server went away";

  server->Kill();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // The trainer finds no server.
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> restarted =
      testing::ServerProcess::Start({}, server->port());
  ASSERT_TRUE(restarted.ok()) << restarted.status();

  const int exit_code = testing::WaitForChild(trainer, kTrainerTimeout);
  const std::string log = testing::ReadFile(scratch.Path("stderr"));
  EXPECT_EQ(exit_code, 0) << log;
  EXPECT_THAT(log, HasSubstr("making the environment again")) << log;
  EXPECT_THAT(log, HasSubstr(absl::StrCat(" episodes, ", kBudget, " steps; reconnected "))) << log;
  EXPECT_THAT(testing::ReadFile(scratch.Path("stdout")), HasSubstr("eval mean_return="));
  absl::StatusOr<Checkpoint> last = ReadCheckpoint(out);
  ASSERT_TRUE(last.ok()) << last.status();
  EXPECT_EQ(last->steps, kBudget);
  const std::vector<std::string> episodes = testing::DataRows(out + "/episodes.csv");
  EXPECT_EQ(static_cast<int64_t>(episodes.size()), last->episodes);
  ExpectContinuousEpisodes(episodes);
  EXPECT_EQ((*restarted)->Stop(), 0);
}

INSTANTIATE_TEST_SUITE_P(OneAndFourCopies, ServerRestartTest, ::testing::Values(0, 4),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return param.param > 0 ? "VectorEnv" : "Env";
                         });

TEST(TrainingFaultsTest, AKilledTrainerResumesFromItsCheckpoint) {
  absl::StatusOr<std::unique_ptr<testing::ServerProcess>> server = testing::ServerProcess::Start();
  ASSERT_TRUE(server.ok()) << server.status();
  const testing::ScratchDir scratch("gymrpc_training_faults_resume");
  const std::string out = scratch.Path("run");
  std::vector<std::string> flags = TrainerFlags((*server)->target(), out);
  const pid_t first = StartTrainer(flags, scratch.Path("stdout1"), scratch.Path("stderr1"));
  ASSERT_GT(first, 0);
  ASSERT_TRUE(WaitForCheckpoint(out, 3'000).ok()) << testing::ReadFile(scratch.Path("stderr1"));
  ASSERT_EQ(kill(first, SIGKILL), 0);
  ASSERT_EQ(testing::WaitForChild(first, kTrainerTimeout), -SIGKILL);
  absl::StatusOr<Checkpoint> killed_at = ReadCheckpoint(out);
  ASSERT_TRUE(killed_at.ok()) << killed_at.status();
  ASSERT_LT(killed_at->steps, kBudget) << "the first trainer finished before it was killed";
  const std::vector<std::string> before = testing::DataRows(out + "/episodes.csv");
  ASSERT_GE(static_cast<int64_t>(before.size()), killed_at->episodes);

  flags.push_back("--resume");
  const pid_t second = StartTrainer(flags, scratch.Path("stdout2"), scratch.Path("stderr2"));
  ASSERT_GT(second, 0);
  const int exit_code = testing::WaitForChild(second, kTrainerTimeout);
  const std::string log = testing::ReadFile(scratch.Path("stderr2"));
  EXPECT_EQ(exit_code, 0) << log;
  EXPECT_THAT(log, HasSubstr(absl::StrCat("from its checkpoint at step ", killed_at->steps)));
  EXPECT_THAT(log,
              HasSubstr(absl::StrCat(kBudget, " steps (resumed at step ", killed_at->steps, ")")));
  EXPECT_THAT(testing::ReadFile(scratch.Path("stdout2")), HasSubstr("eval mean_return="));
  absl::StatusOr<Checkpoint> last = ReadCheckpoint(out);
  ASSERT_TRUE(last.ok()) << last.status();
  EXPECT_EQ(last->steps, kBudget);

  // The episodes up to the checkpoint are the first trainer's rows, as it wrote them (wall
  // times included); the second trainer's follow on from there.
  const std::vector<std::string> after = testing::DataRows(out + "/episodes.csv");
  ASSERT_GT(static_cast<int64_t>(after.size()), killed_at->episodes);
  EXPECT_EQ(static_cast<int64_t>(after.size()), last->episodes);
  for (int64_t i = 0; i < killed_at->episodes; ++i) EXPECT_EQ(after[i], before[i]) << i;
  EXPECT_GT(IntColumn(after[killed_at->episodes], 1), killed_at->steps);
  ExpectContinuousEpisodes(after);
  // One evaluation at each multiple of --eval_every, none repeated.
  std::vector<int64_t> evaluated;
  for (const std::string& row : testing::DataRows(out + "/eval.csv"))
    evaluated.push_back(IntColumn(row, 0));
  EXPECT_EQ(evaluated, (std::vector<int64_t>{5'000, 10'000, 15'000, 20'000, 25'000, 30'000}));
  EXPECT_EQ((*server)->Stop(), 0);
}

}  // namespace
}  // namespace gymrpc::train
