#include "tests/integration/server_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "tests/integration/child_process.h"

namespace gymrpc::testing {

absl::StatusOr<std::unique_ptr<ServerProcess>> ServerProcess::Start(std::vector<std::string> flags,
                                                                    int port) {
  int out[2];
  if (pipe2(out, O_CLOEXEC) != 0) return absl::InternalError("pipe failed");
  std::vector<std::string> args = {GYMRPC_SERVER_PATH, "--host=127.0.0.1",
                                   absl::StrCat("--port=", port)};
  args.insert(args.end(), flags.begin(), flags.end());
  const pid_t pid = SpawnChild(args, out[1]);
  close(out[1]);
  if (pid < 0) {
    close(out[0]);
    return absl::InternalError(absl::StrCat("cannot start ", args[0]));
  }

  // Read stdout until the listening line, with a bounded wait.
  constexpr char kPrefix[] = "gymrpc-server listening on ";
  std::string output;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    if (const size_t end = output.find('\n'); end != std::string::npos) {
      const std::string line = output.substr(0, end);
      if (!absl::StartsWith(line, kPrefix)) break;
      const std::string target = line.substr(sizeof(kPrefix) - 1);
      int listening_port = 0;
      if (!absl::SimpleAtoi(target.substr(target.rfind(':') + 1), &listening_port)) break;
      return std::unique_ptr<ServerProcess>(new ServerProcess(pid, out[0], target, listening_port));
    }
    pollfd fd{out[0], POLLIN, 0};
    if (poll(&fd, 1, 100) <= 0) continue;
    char buffer[256];
    const ssize_t n = read(out[0], buffer, sizeof(buffer));
    if (n <= 0) break;
    output.append(buffer, static_cast<size_t>(n));
  }
  close(out[0]);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return absl::InternalError(
      absl::StrCat("the server did not report listening; it printed: ", output));
}

int ServerProcess::Stop() { return End(SIGTERM); }

void ServerProcess::Kill() { End(SIGKILL); }

int ServerProcess::End(int signal) {
  if (stopped_) return exit_code_;
  stopped_ = true;
  kill(pid_, signal);
  int status = 0;
  waitpid(pid_, &status, 0);
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  close(stdout_fd_);
  return exit_code_;
}

ServerProcess::~ServerProcess() { Stop(); }

}  // namespace gymrpc::testing
