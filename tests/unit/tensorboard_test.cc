// TensorBoard event files: CRC-32C against its published check values, a written file read
// back record by record as TensorFlow's TFRecord reader reads it (length, its masked CRC,
// data, the data's masked CRC), and every kind of damage to a file refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "rl/tensorboard/crc32c.h"
#include "rl/tensorboard/event.pb.h"
#include "rl/tensorboard/event_reader.h"
#include "rl/tensorboard/event_writer.h"
#include "tests/scratch_dir.h"

namespace gymrpc::tensorboard {
namespace {

TEST(Crc32cTest, MatchesThePublishedCheckValues) {
  EXPECT_EQ(Crc32c(""), 0u);
  EXPECT_EQ(Crc32c("123456789"), 0xe3069283u);            // The check value of CRC-32C (RFC 3720).
  EXPECT_EQ(Crc32c(std::string(32, '\0')), 0x8a9136aau);  // RFC 3720's 32 zero bytes.
  EXPECT_NE(MaskedCrc32c("123456789"), Crc32c("123456789"));
}

TEST(EventWriterTest, WritesScalarsThatReadBackAsTfRecordEvents) {
  const testing::ScratchDir scratch("gymrpc_tensorboard_test");
  const std::string dir = scratch.Path("run");
  absl::StatusOr<std::unique_ptr<EventWriter>> writer = EventWriter::Open(dir);
  ASSERT_TRUE(writer.ok()) << writer.status();
  EXPECT_EQ(std::filesystem::path((*writer)->path()).parent_path(), dir);
  EXPECT_THAT(std::filesystem::path((*writer)->path()).filename().string(),
              ::testing::StartsWith("events.out.tfevents."));
  ASSERT_TRUE((*writer)->AddScalar("train/episode_return", 3, -12.5).ok());
  ASSERT_TRUE((*writer)->AddScalar("eval/mean_return", 1000, 7.25).ok());

  // Flushed as written: readable while the writer is open.
  absl::StatusOr<std::vector<Event>> read = ReadEventFile((*writer)->path());
  ASSERT_TRUE(read.ok()) << read.status();
  const std::vector<Event>& events = *read;
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].file_version(), "brain.Event:2");
  EXPECT_GT(events[0].wall_time(), 1.6e9);  // Seconds since the epoch, not since start.
  EXPECT_EQ(events[1].step(), 3);
  ASSERT_EQ(events[1].summary().value_size(), 1);
  EXPECT_EQ(events[1].summary().value(0).tag(), "train/episode_return");
  EXPECT_EQ(events[1].summary().value(0).simple_value(), -12.5f);
  EXPECT_EQ(events[2].step(), 1000);
  EXPECT_EQ(events[2].summary().value(0).tag(), "eval/mean_return");
  EXPECT_EQ(events[2].summary().value(0).simple_value(), 7.25f);
  EXPECT_GE(events[2].wall_time(), events[0].wall_time());
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(EventReaderTest, DamagedFilesAreDataLossNamingTheRecord) {
  const testing::ScratchDir scratch("gymrpc_tensorboard_test");
  absl::StatusOr<std::unique_ptr<EventWriter>> writer = EventWriter::Open(scratch.Path("run"));
  ASSERT_TRUE(writer.ok()) << writer.status();
  ASSERT_TRUE((*writer)->AddScalar("loss", 1, 0.5).ok());
  const std::string path = (*writer)->path();
  writer->reset();
  ASSERT_EQ(ReadEventFile(path)->size(), 2u);
  const std::string good = ReadBytes(path);
  const std::vector<std::pair<std::string, std::function<void(std::string&)>>> damages = {
      {"truncated data", [](std::string& b) { b.resize(b.size() - 3); }},
      {"a truncated header", [](std::string& b) { b += std::string(5, '\0'); }},
      {"data whose CRC", [](std::string& b) { b[b.size() - 6] ^= 0x01; }},
      {"a length whose CRC", [](std::string& b) { b[0] ^= 0x01; }},
  };
  for (const auto& [message, damage] : damages) {
    std::string damaged = good;
    damage(damaged);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << damaged;
    absl::StatusOr<std::vector<Event>> read = ReadEventFile(path);
    EXPECT_EQ(read.status().code(), absl::StatusCode::kDataLoss) << message;
    EXPECT_THAT(std::string(read.status().message()), ::testing::HasSubstr(message));
  }
  EXPECT_EQ(ReadEventFile(scratch.Path("missing")).status().code(), absl::StatusCode::kNotFound);
}

TEST(EventWriterTest, AnUnwritableDirectoryIsAnError) {
  const testing::ScratchDir scratch("gymrpc_tensorboard_test");
  std::ofstream(scratch.Path("a_file")) << "not a directory";
  absl::StatusOr<std::unique_ptr<EventWriter>> writer =
      EventWriter::Open(scratch.Path("a_file/run"));
  EXPECT_FALSE(writer.ok());
  EXPECT_THAT(std::string(writer.status().message()), ::testing::HasSubstr("a_file"));
}

}  // namespace
}  // namespace gymrpc::tensorboard
