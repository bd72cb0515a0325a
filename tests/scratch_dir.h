// ScratchDir: a directory of this test process's own, removed when it goes. CTest runs each test
// case in a process of its own and several at once, so two cases that wrote to the same fixed
// name under TempDir() would overwrite or delete each other's files.
#ifndef GYMRPC_TESTS_SCRATCH_DIR_H_
#define GYMRPC_TESTS_SCRATCH_DIR_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace gymrpc::testing {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : dir_(std::filesystem::path(::testing::TempDir()) /
             (name + "." + std::to_string(getpid()))) {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    std::error_code ignored;  // A test that fails to clean up should not fail for it.
    std::filesystem::remove_all(dir_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // `file` inside the directory.
  std::string Path(const std::string& file) const { return (dir_ / file).string(); }

 private:
  std::filesystem::path dir_;
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_SCRATCH_DIR_H_
