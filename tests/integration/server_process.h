// ServerProcess: the real gymrpc-server binary, started on 127.0.0.1 port 0 for a test. It reads
// the "listening on" line to learn the port the kernel picked, and stops the server with SIGTERM.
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
  // Starts the server with `flags` added to --host=127.0.0.1 --port=0, and waits (up to 30 s)
  // for it to listen.
  static absl::StatusOr<std::unique_ptr<ServerProcess>> Start(std::vector<std::string> flags = {});
  // Stops the server if it still runs.
  ~ServerProcess();

  // "127.0.0.1:PORT".
  const std::string& target() const { return target_; }
  pid_t pid() const { return pid_; }

  // Sends SIGTERM and waits for the exit; returns the exit code (-signal if killed by one).
  int Stop();

 private:
  ServerProcess(pid_t pid, int stdout_fd, std::string target)
      : pid_(pid), stdout_fd_(stdout_fd), target_(std::move(target)) {}

  pid_t pid_;
  // Kept open while the server runs, so that a later write to its stdout cannot SIGPIPE it.
  int stdout_fd_;
  std::string target_;
  bool stopped_ = false;
  int exit_code_ = 0;
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_SERVER_PROCESS_H_
