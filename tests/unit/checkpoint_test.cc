// Checkpoint files and the logs a resumed run goes on with: what is written is read back
// exactly, a checkpoint always names a whole agent file, damaged ones are refused, and
// CsvWriter::Continue keeps the rows up to a checkpoint and appends after them.
#include "rl/train/checkpoint.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/train/csv_writer.h"
#include "tests/log_files.h"
#include "tests/scratch_dir.h"

namespace gymrpc::train {
namespace {

using ::testing::HasSubstr;

// Saves one number; Save fails when told to.
class NumberAgent final : public agents::Agent {
 public:
  explicit NumberAgent(int number) : number_(number) {}
  Tensor Act(const Tensor&, bool) override { return Tensor::Scalar(int64_t{0}); }
  void Observe(const agents::Experience&) override {}
  absl::Status Save(const std::string& path) const override {
    if (fail_saves) return absl::UnavailableError("disk full");
    std::ofstream(path) << number_;
    return absl::OkStatus();
  }
  absl::Status Load(const std::string& path) override {
    std::ifstream(path) >> number_;
    return absl::OkStatus();
  }
  int number() const { return number_; }
  bool fail_saves = false;

 private:
  int number_;
};

void WriteFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

Checkpoint Example(int64_t number) {
  Checkpoint checkpoint;
  checkpoint.steps = 12'345;
  checkpoint.episodes = 67;
  checkpoint.evaluations = 3;
  checkpoint.best_eval_mean_return = 0.1 + 0.2;  // Not a short decimal.
  checkpoint.best_eval_step = 10'000;
  checkpoint.stopped_early = true;
  checkpoint.wall_seconds = 12.75;
  checkpoint.number = number;
  return checkpoint;
}

TEST(CheckpointTest, WhatIsSavedIsReadBackExactly) {
  const testing::ScratchDir scratch("gymrpc_checkpoint_test");
  const std::string dir = scratch.dir().string();
  ASSERT_TRUE(SaveCheckpoint(dir, NumberAgent(7), Example(4)).ok());
  absl::StatusOr<Checkpoint> read = ReadCheckpoint(dir);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->steps, 12'345);
  EXPECT_EQ(read->episodes, 67);
  EXPECT_EQ(read->evaluations, 3);
  EXPECT_EQ(read->best_eval_mean_return, 0.1 + 0.2);
  EXPECT_EQ(read->best_eval_step, 10'000);
  EXPECT_TRUE(read->stopped_early);
  EXPECT_EQ(read->wall_seconds, 12.75);
  EXPECT_EQ(read->number, 4);
  EXPECT_EQ(read->policy_file, "checkpoint_policy_4");
  NumberAgent loaded(0);
  ASSERT_TRUE(loaded.Load(scratch.Path(read->policy_file)).ok());
  EXPECT_EQ(loaded.number(), 7);
}

TEST(CheckpointTest, ANewCheckpointReplacesTheOldOneAndItsAgentFile) {
  const testing::ScratchDir scratch("gymrpc_checkpoint_test");
  const std::string dir = scratch.dir().string();
  ASSERT_TRUE(SaveCheckpoint(dir, NumberAgent(1), Example(1)).ok());
  // An agent file that a process killed before its checkpoint file left behind.
  WriteFile(scratch.Path("checkpoint_policy_9"), "9");
  ASSERT_TRUE(SaveCheckpoint(dir, NumberAgent(2), Example(2)).ok());
  EXPECT_EQ(ReadCheckpoint(dir)->policy_file, "checkpoint_policy_2");
  EXPECT_FALSE(std::filesystem::exists(scratch.Path("checkpoint_policy_1")));
  EXPECT_FALSE(std::filesystem::exists(scratch.Path("checkpoint_policy_9")));
  EXPECT_FALSE(std::filesystem::exists(scratch.Path("checkpoint.tmp")));
  EXPECT_EQ(testing::ReadFile(scratch.Path("checkpoint_policy_2")), "2");
}

TEST(CheckpointTest, AFailedSaveLeavesTheLastCheckpointWhole) {
  const testing::ScratchDir scratch("gymrpc_checkpoint_test");
  const std::string dir = scratch.dir().string();
  ASSERT_TRUE(SaveCheckpoint(dir, NumberAgent(1), Example(1)).ok());
  NumberAgent failing(2);
  failing.fail_saves = true;
  EXPECT_EQ(SaveCheckpoint(dir, failing, Example(2)).code(), absl::StatusCode::kUnavailable);
  absl::StatusOr<Checkpoint> read = ReadCheckpoint(dir);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->policy_file, "checkpoint_policy_1");
  EXPECT_EQ(testing::ReadFile(scratch.Path("checkpoint_policy_1")), "1");
}

TEST(CheckpointTest, NoCheckpointIsNotFoundAndADamagedOneIsDataLoss) {
  const testing::ScratchDir scratch("gymrpc_checkpoint_test");
  const std::string dir = scratch.dir().string();
  EXPECT_EQ(ReadCheckpoint(dir).status().code(), absl::StatusCode::kNotFound);
  ASSERT_TRUE(SaveCheckpoint(dir, NumberAgent(1), Example(1)).ok());
  const std::string whole = testing::ReadFile(scratch.Path("checkpoint"));
  const std::vector<std::pair<std::string, std::string>> damaged = {
      {"not a checkpoint\n", "is not a gymrpc checkpoint"},
      {whole.substr(0, whole.find("episodes")), "no 'episodes' line"},
      {std::string(whole).replace(whole.find("steps 12345"), 11, "steps many"),
       "is not a whole number"},
      {std::string(whole).replace(whole.find("checkpoint_policy_1"), 19, "checkpoint_policy_8"),
       "names the agent file 'checkpoint_policy_8'"},
  };
  for (const auto& [text, problem] : damaged) {
    WriteFile(scratch.Path("checkpoint"), text);
    const absl::Status status = ReadCheckpoint(dir).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss) << text;
    EXPECT_THAT(std::string(status.message()), HasSubstr(problem));
  }
}

TEST(CsvWriterTest, ContinueKeepsTheRowsUpToTheCheckpointAndAppends) {
  const testing::ScratchDir scratch("gymrpc_checkpoint_test");
  const std::string path = scratch.Path("log.csv");
  {
    auto writer = CsvWriter::Open(path, {"a", "b"});
    ASSERT_TRUE(writer.ok()) << writer.status();
    for (int row = 1; row <= 4; ++row) {
      ASSERT_TRUE((*writer)->Write({std::to_string(row), "x"}).ok());
    }
  }
  auto continued = CsvWriter::Continue(path, {"a", "b"}, 2);
  ASSERT_TRUE(continued.ok()) << continued.status();
  ASSERT_TRUE((*continued)->Write({"3", "y"}).ok());
  EXPECT_EQ(testing::ReadFile(path), "a,b\n1,x\n2,x\n3,y\n");

  EXPECT_EQ(CsvWriter::Continue(path, {"a", "c"}, 1).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(CsvWriter::Continue(path, {"a", "b"}, 9).status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(CsvWriter::Continue(scratch.Path("none.csv"), {"a", "b"}, 0).status().code(),
            absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace gymrpc::train
