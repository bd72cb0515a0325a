// EchoServerProcess: bench/grpc_echo_server run as a child process for the length of a bench,
// the way bench_server.h runs gymrpc-server, so that the echo and gymrpc are measured alike:
// each server in a process of its own, with its own gRPC poller, apart from the bench's client.
#ifndef GYMRPC_BENCH_ECHO_SERVER_PROCESS_H_
#define GYMRPC_BENCH_ECHO_SERVER_PROCESS_H_

#include <sys/types.h>

#include <memory>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gymrpc::bench {

class EchoServerProcess {
 public:
  // Starts the server and waits (up to 10 s) for its "listening on" line.
  static absl::StatusOr<std::unique_ptr<EchoServerProcess>> Start();
  // Kills the server if it was not stopped.
  ~EchoServerProcess();
  EchoServerProcess(const EchoServerProcess&) = delete;
  EchoServerProcess& operator=(const EchoServerProcess&) = delete;

  // "127.0.0.1:PORT".
  const std::string& target() const { return target_; }

  // SIGTERM and wait; an error unless the server exits 0. Close the channels to it first.
  absl::Status Stop();

 private:
  EchoServerProcess(pid_t pid, int stdout_fd, std::string target)
      : pid_(pid), stdout_fd_(stdout_fd), target_(std::move(target)) {}

  pid_t pid_;
  // Kept open while the server runs, so that a later write to its stdout cannot SIGPIPE it.
  int stdout_fd_;
  std::string target_;
  bool stopped_ = false;
};

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_ECHO_SERVER_PROCESS_H_
