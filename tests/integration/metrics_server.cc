#include "tests/integration/metrics_server.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "tests/integration/child_process.h"

namespace gymrpc::testing {
namespace {

constexpr char kListening[] = "gymrpc-server listening on ";
constexpr char kMetrics[] = "gymrpc-server metrics on ";

// The first `count` lines `fd` gives within `timeout`; InternalError, with what came, otherwise.
absl::StatusOr<std::vector<std::string>> ReadLines(int fd, size_t count,
                                                   std::chrono::seconds timeout) {
  std::string output;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    std::vector<std::string> lines = absl::StrSplit(output, '\n');
    if (lines.size() > count) {
      lines.resize(count);
      return lines;
    }
    pollfd ready{fd, POLLIN, 0};
    if (poll(&ready, 1, 100) <= 0) continue;
    char buffer[256];
    const ssize_t n = read(fd, buffer, sizeof(buffer));
    if (n <= 0) break;
    output.append(buffer, static_cast<size_t>(n));
  }
  return absl::InternalError(
      absl::StrCat("did not print its listening and metrics lines; it printed: ", output));
}

}  // namespace

absl::StatusOr<std::unique_ptr<MetricsServer>> MetricsServer::Start(
    std::vector<std::string> flags) {
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) return absl::InternalError("pipe failed");
  std::vector<std::string> args = {GYMRPC_SERVER_PATH, "--host=127.0.0.1", "--port=0",
                                   "--metrics_address=127.0.0.1:0", "--drain_seconds=0"};
  args.insert(args.end(), flags.begin(), flags.end());
  const pid_t pid = SpawnChild(args, out[1]);
  close(out[1]);
  if (pid < 0) {
    close(out[0]);
    return absl::InternalError(absl::StrCat("cannot start ", args[0]));
  }
  absl::StatusOr<std::vector<std::string>> lines = ReadLines(out[0], 2, std::chrono::seconds(30));
  if (lines.ok() && absl::StartsWith((*lines)[0], kListening) &&
      absl::StartsWith((*lines)[1], kMetrics)) {
    return std::unique_ptr<MetricsServer>(
        new MetricsServer(pid, out[0], (*lines)[0].substr(sizeof(kListening) - 1),
                          (*lines)[1].substr(sizeof(kMetrics) - 1)));
  }
  close(out[0]);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return lines.ok() ? absl::InternalError(
                          absl::StrCat("unexpected lines: ", (*lines)[0], " / ", (*lines)[1]))
                    : lines.status();
}

int MetricsServer::Stop() {
  if (stopped_) return exit_code_;
  stopped_ = true;
  kill(pid_, SIGTERM);
  int status = 0;
  waitpid(pid_, &status, 0);
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  close(stdout_fd_);
  return exit_code_;
}

MetricsServer::~MetricsServer() { Stop(); }

}  // namespace gymrpc::testing
