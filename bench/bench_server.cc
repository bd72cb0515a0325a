#include "bench/bench_server.h"

#include <utility>

#include "absl/strings/str_cat.h"

namespace gymrpc::bench {

absl::StatusOr<std::unique_ptr<testing::ServerProcess>> StartBenchServer(
    std::vector<std::string> flags) {
  flags.push_back("--drain_seconds=0");
  return testing::ServerProcess::Start(std::move(flags));
}

absl::Status StopBenchServer(testing::ServerProcess& server) {
  const int code = server.Stop();
  if (code == 0) return absl::OkStatus();
  return absl::InternalError(absl::StrCat("gymrpc-server exited with ", code));
}

}  // namespace gymrpc::bench
