// The figures of server_memory_bench: what the server holds, read from its resident set size
// (resident_memory.h). Each figure starts a fresh server, since memory freed by one figure's
// environments stays with the allocator and would hide the next figure's.
#ifndef GYMRPC_BENCH_MEMORY_FIGURES_H_
#define GYMRPC_BENCH_MEMORY_FIGURES_H_

#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "bench/figure.h"
#include "tests/integration/server_process.h"

namespace gymrpc::bench {

// Starts a fresh gymrpc-server, with room (--max_envs) for every environment a figure holds.
using ServerStarter = std::function<absl::StatusOr<std::unique_ptr<testing::ServerProcess>>()>;

// KiB of server RSS per live `env_id`: `count` environments made, reset and stepped once (as
// environments in use), all alive at once, then closed. Baseline: the idle server's RSS, read
// after one environment was made, used and closed (so that the connection and first-call
// allocations do not count as per environment). `count_note`, when not empty, says in the
// baseline's text why `count` is what it is. No target.
absl::StatusOr<Figure> LiveEnvMemoryFigure(const ServerStarter& start_server,
                                           const std::string& env_id, int count,
                                           const std::string& count_note = "");

// The server's RSS after `cycles` cycles of make then close of `env_id`, against its RSS after
// the first `first_cycles`: a leak shows as growth. Target: ratio at most 1.05 (no growth).
absl::StatusOr<Figure> MakeCloseLeakFigure(const ServerStarter& start_server,
                                           const std::string& env_id, int first_cycles, int cycles);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_MEMORY_FIGURES_H_
