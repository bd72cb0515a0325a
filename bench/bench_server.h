// The gymrpc-server a figure bench measures: the real binary, started through the integration
// tests' ServerProcess on 127.0.0.1, port 0, and stopped cleanly, so that a server that fails to
// stop shows as an error of the run.
#ifndef GYMRPC_BENCH_BENCH_SERVER_H_
#define GYMRPC_BENCH_BENCH_SERVER_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "tests/integration/server_process.h"

namespace gymrpc::bench {

// With `flags` and no drain: nothing is in flight at the end, and a run should not wait a
// second for nothing.
absl::StatusOr<std::unique_ptr<testing::ServerProcess>> StartBenchServer(
    std::vector<std::string> flags = {});

// SIGTERM and wait; an error unless the server exits 0. Close the channels to it first: its
// shutdown waits for open connections, up to its grace period.
absl::Status StopBenchServer(testing::ServerProcess& server);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_BENCH_SERVER_H_
