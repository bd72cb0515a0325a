// ServerProcess: the real gymrpc-server binary, started on 127.0.0.1 port 0 for a test. It reads
// the "listening on" line to learn the port the kernel picked, and stops the server with SIGTERM
// (or kills it, as a crash). A test restarts a server by starting another on the first one's
// port.
#ifndef GYMRPC_TESTS_INTEGRATION_SERVER_PROCESS_H_
#define GYMRPC_TESTS_INTEGRATION_SERVER_PROCESS_H_

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::testing {

class ServerProcess {
 public:
  // Starts the server with `flags` added to --host=127.0.0.1 --port=`port` (0: the kernel
  // picks one), and waits (up to 30 s) for it to listen.
  static absl::StatusOr<std::unique_ptr<ServerProcess>> Start(std::vector<std::string> flags = {},
                                                              int port = 0);
  // Stops the server if it still runs.
  ~ServerProcess();

  // "127.0.0.1:PORT".
  const std::string& target() const { return target_; }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }

  // Sends SIGTERM and waits for the exit; returns the exit code (-signal if killed by one).
  int Stop();
  // Sends SIGKILL (a crash: nothing is drained or closed) and waits for the end.
  void Kill();

 private:
  ServerProcess(pid_t pid, int stdout_fd, std::string target, int port)
      : pid_(pid), stdout_fd_(stdout_fd), target_(std::move(target)), port_(port) {}
  // Sends `signal`, waits for the exit and records it.
  int End(int signal);

  pid_t pid_;
  // Kept open while the server runs, so that a later write to its stdout cannot SIGPIPE it.
  int stdout_fd_;
  std::string target_;
  int port_;
  bool stopped_ = false;
  int exit_code_ = 0;
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_SERVER_PROCESS_H_
