// SpawnChild: starts a program of the build for a test, tied to the test. A test that aborts
// (a failed ASSERT in a fixture, a crash) leaves no orphan behind: an orphan would keep CTest's
// output pipe open, and CTest would wait for it until the test's timeout.
#ifndef GYMRPC_TESTS_INTEGRATION_CHILD_PROCESS_H_
#define GYMRPC_TESTS_INTEGRATION_CHILD_PROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace gymrpc::testing {

// Runs args[0] with `args`, its stdout on `stdout_fd` and its stderr on `stderr_fd` when they
// are not -1. The child is killed (SIGKILL) when the thread that spawned it ends, so spawn from
// the test's own thread. Returns the child's pid, or -1 if it could not be started.
pid_t SpawnChild(const std::vector<std::string>& args, int stdout_fd = -1, int stderr_fd = -1);

// Waits up to `timeout` for `pid` (a child) to exit: its exit code, -signal if a signal ended
// it, or -1000 (after killing it) if it was still running.
int WaitForChild(pid_t pid, std::chrono::seconds timeout);

// Runs args[0] with `args` to its end (at most `timeout`), its stdout and stderr to the files
// `stdout_path` and `stderr_path`: WaitForChild's result, or -1 if it could not be started.
int RunChild(const std::vector<std::string>& args, const std::string& stdout_path,
             const std::string& stderr_path, std::chrono::seconds timeout);

// Reads a server's stdout (`fd`) until its first line and returns what follows `prefix` there
// (the address it listens on). InternalError, with what it printed, when the line starts
// otherwise, the server closes its stdout, or `timeout` passes first.
absl::StatusOr<std::string> ReadListeningLine(int fd, absl::string_view prefix,
                                              std::chrono::seconds timeout);

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_CHILD_PROCESS_H_
