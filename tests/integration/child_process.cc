#include "tests/integration/child_process.h"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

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

}  // namespace gymrpc::testing
