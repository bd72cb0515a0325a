// MetricsServer: the real gymrpc-server with --metrics_address=127.0.0.1:0, started for a
// metrics test on 127.0.0.1, port 0. It prints its listening line, then "gymrpc-server metrics
// on 127.0.0.1:PORT"; both are read to learn the ports the kernel picked.
#ifndef GYMRPC_TESTS_INTEGRATION_METRICS_SERVER_H_
#define GYMRPC_TESTS_INTEGRATION_METRICS_SERVER_H_

#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::testing {

class MetricsServer {
 public:
  // With `flags` beside the address ones; waits (up to 30 s) for both lines.
  static absl::StatusOr<std::unique_ptr<MetricsServer>> Start(std::vector<std::string> flags = {});
  // Stops the server if it still runs.
  ~MetricsServer();
  MetricsServer(const MetricsServer&) = delete;
  MetricsServer& operator=(const MetricsServer&) = delete;

  // "127.0.0.1:PORT" of the gRPC service and of the metrics.
  const std::string& target() const { return target_; }
  const std::string& metrics_target() const { return metrics_target_; }

  // SIGTERM, then the exit code (-signal if killed by one).
  int Stop();

 private:
  MetricsServer(pid_t pid, int stdout_fd, std::string target, std::string metrics_target)
      : pid_(pid),
        stdout_fd_(stdout_fd),
        target_(std::move(target)),
        metrics_target_(std::move(metrics_target)) {}

  pid_t pid_;
  // Open while the server runs, so that a later write to its stdout cannot SIGPIPE it.
  int stdout_fd_;
  std::string target_;
  std::string metrics_target_;
  bool stopped_ = false;
  int exit_code_ = 0;
};

}  // namespace gymrpc::testing

#endif  // GYMRPC_TESTS_INTEGRATION_METRICS_SERVER_H_
