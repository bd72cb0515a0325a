#include "tests/integration/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <thread>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace gymrpc::testing {

pid_t SpawnChild(const std::vector<std::string>& args, int stdout_fd, int stderr_fd) {
  if (args.empty()) return -1;
  // Everything the child needs is built before fork: after it, the child may only make
  // async-signal-safe calls (the parent has other threads).
  std::vector<std::string> copies = args;
  std::vector<char*> argv;
  for (std::string& arg : copies) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;  // The parent, or -1 if fork failed.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127);  // The parent died before prctl took effect.
  if (stdout_fd != -1 && stdout_fd != STDOUT_FILENO) dup2(stdout_fd, STDOUT_FILENO);
  if (stderr_fd != -1 && stderr_fd != STDERR_FILENO) dup2(stderr_fd, STDERR_FILENO);
  if (stdout_fd > STDERR_FILENO) close(stdout_fd);
  if (stderr_fd > STDERR_FILENO && stderr_fd != stdout_fd) close(stderr_fd);
  execv(argv[0], argv.data());
  _exit(127);
}

int WaitForChild(pid_t pid, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1000;
}

int RunChild(const std::vector<std::string>& args, const std::string& stdout_path,
             const std::string& stderr_path, std::chrono::seconds timeout) {
  const int out = open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const pid_t pid = out < 0 || err < 0 ? -1 : SpawnChild(args, out, err);
  if (out >= 0) close(out);
  if (err >= 0) close(err);
  return pid < 0 ? -1 : WaitForChild(pid, timeout);
}

absl::StatusOr<std::string> ReadListeningLine(int fd, absl::string_view prefix,
                                              std::chrono::seconds timeout) {
  std::string output;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (const size_t end = output.find('\n'); end != std::string::npos) {
      const std::string line = output.substr(0, end);
      if (!absl::StartsWith(line, prefix)) break;
      return line.substr(prefix.size());
    }
    pollfd ready{fd, POLLIN, 0};
    if (poll(&ready, 1, 100) <= 0) continue;
    char buffer[256];
    const ssize_t n = read(fd, buffer, sizeof(buffer));
    if (n <= 0) break;
    output.append(buffer, static_cast<size_t>(n));
  }
  return absl::InternalError(absl::StrCat("did not report listening; it printed: ", output));
}

}  // namespace gymrpc::testing
