// WriteFileAtomically: the bytes arrive whole, replace what was there, leave no temporary
// behind, and a failure names the file and the OS error and leaves the old file as it was.
#include "common/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/log_files.h"
#include "tests/scratch_dir.h"

namespace gymrpc {
namespace {

using ::testing::HasSubstr;

TEST(AtomicFileTest, WritesTheBytesAndLeavesNoTemporary) {
  const testing::ScratchDir scratch("atomic_file_write");
  const std::string path = scratch.Path("file");
  const std::string bytes("binary\0bytes\nand lines\n", 23);
  ASSERT_TRUE(WriteFileAtomically(path, bytes).ok());
  EXPECT_EQ(testing::ReadFile(path), bytes);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(AtomicFileTest, ReplacesAnExistingFileAndATemporaryADeadWriterLeft) {
  const testing::ScratchDir scratch("atomic_file_replace");
  const std::string path = scratch.Path("file");
  std::ofstream(path) << "the old contents, longer than the new";
  std::ofstream(path + ".tmp") << "half written by a process that died";
  ASSERT_TRUE(WriteFileAtomically(path, "new").ok());
  EXPECT_EQ(testing::ReadFile(path), "new");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  ASSERT_TRUE(WriteFileAtomically(path, "").ok());
  EXPECT_EQ(testing::ReadFile(path), "");
}

TEST(AtomicFileTest, AMissingDirectoryIsNotFoundNamingThePath) {
  const testing::ScratchDir scratch("atomic_file_missing");
  const std::string path = scratch.Path("no_such_dir/file");
  const absl::Status status = WriteFileAtomically(path, "bytes");
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(status.message(), HasSubstr(path));
  EXPECT_THAT(status.message(), HasSubstr("No such file or directory"));
}

TEST(AtomicFileTest, AFailedRenameLeavesTheTargetAndNoTemporary) {
  const testing::ScratchDir scratch("atomic_file_rename");
  // A non-empty directory cannot be replaced by a file.
  const std::string path = scratch.Path("a_directory");
  std::filesystem::create_directories(path + "/inside");
  const absl::Status status = WriteFileAtomically(path, "bytes");
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr(path));
  EXPECT_THAT(status.message(), HasSubstr("renaming"));
  EXPECT_TRUE(std::filesystem::is_directory(path + "/inside"));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

}  // namespace
}  // namespace gymrpc
