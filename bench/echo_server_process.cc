#include "bench/echo_server_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "tests/integration/child_process.h"

namespace gymrpc::bench {
namespace {

constexpr char kListeningPrefix[] = "grpc_echo_server listening on ";

}  // namespace

absl::StatusOr<std::unique_ptr<EchoServerProcess>> EchoServerProcess::Start() {
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) return absl::InternalError("pipe failed");
  const pid_t pid = testing::SpawnChild({GYMRPC_ECHO_SERVER_PATH}, out[1]);
  close(out[1]);
  if (pid < 0) {
    close(out[0]);
    return absl::InternalError("cannot start grpc_echo_server");
  }
  absl::StatusOr<std::string> target =
      testing::ReadListeningLine(out[0], kListeningPrefix, std::chrono::seconds(10));
  if (target.ok()) {
    return std::unique_ptr<EchoServerProcess>(
        new EchoServerProcess(pid, out[0], *std::move(target)));
  }
  close(out[0]);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return absl::InternalError(absl::StrCat("grpc_echo_server ", target.status().message()));
}

absl::Status EchoServerProcess::Stop() {
  if (stopped_) return absl::OkStatus();
  stopped_ = true;
  kill(pid_, SIGTERM);
  int status = 0;
  waitpid(pid_, &status, 0);
  close(stdout_fd_);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return absl::OkStatus();
  return absl::InternalError(absl::StrCat("grpc_echo_server ended with ",
                                          WIFEXITED(status)
                                              ? absl::StrCat("exit code ", WEXITSTATUS(status))
                                              : absl::StrCat("signal ", WTERMSIG(status))));
}

EchoServerProcess::~EchoServerProcess() {
  if (stopped_) return;
  kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
  close(stdout_fd_);
}

}  // namespace gymrpc::bench
