#include "tests/integration/server_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>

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
  absl::StatusOr<std::string> target = ReadListeningLine(out[0], kPrefix, std::chrono::seconds(30));
  int listening_port = 0;
  if (target.ok() && absl::SimpleAtoi(target->substr(target->rfind(':') + 1), &listening_port)) {
    return std::unique_ptr<ServerProcess>(
        new ServerProcess(pid, out[0], *std::move(target), listening_port));
  }
  close(out[0]);
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return absl::InternalError(
      absl::StrCat("the server ", target.ok() ? absl::StrCat("listens on a bad address: ", *target)
                                              : std::string(target.status().message())));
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
