// ToolTest: the fixture of the command-line tools' tests (gymrpc-train, gymrpc-episode): a real
// server of its own, a scratch directory, and Run, which runs a tool against that server as a
// child process.
#ifndef GYMRPC_TESTS_INTEGRATION_TOOL_TEST_H_
#define GYMRPC_TESTS_INTEGRATION_TOOL_TEST_H_

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tests/integration/child_process.h"
#include "tests/integration/server_process.h"
#include "tests/log_files.h"
#include "tests/scratch_dir.h"

namespace gymrpc::testing {

class ToolTest : public ::testing::Test {
 protected:
  // `scratch` names the scratch directory; a tool still running after `timeout` is killed.
  ToolTest(const std::string& scratch, std::chrono::seconds timeout)
      : scratch_(scratch), timeout_(timeout) {}

  void SetUp() override {
    absl::StatusOr<std::unique_ptr<ServerProcess>> server = ServerProcess::Start();
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
  }

  // Runs `program` with --server and `flags`; its exit code, stdout in out_, stderr in err_.
  int Run(const std::string& program, std::vector<std::string> flags) {
    flags.insert(flags.begin(), {program, "--server=" + server_->target()});
    const int code = RunChild(flags, scratch_.Path("stdout"), scratch_.Path("stderr"), timeout_);
    out_ = ReadFile(scratch_.Path("stdout"));
    err_ = ReadFile(scratch_.Path("stderr"));
    return code;
  }

  ScratchDir scratch_;
  std::unique_ptr<ServerProcess> server_;
  std::string out_;
  std::string err_;

 private:
  std::chrono::seconds timeout_;
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_TOOL_TEST_H_
