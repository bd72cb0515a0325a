// The resident set size of a process, as Linux reports it in /proc/<pid>/status (VmRSS): the
// memory figures' measure of what the server holds.
#ifndef GYMRPC_BENCH_RESIDENT_MEMORY_H_
#define GYMRPC_BENCH_RESIDENT_MEMORY_H_

#include <sys/types.h>

#include <cstdint>

#include "absl/status/statusor.h"

namespace gymrpc::bench {

// VmRSS of `pid` in KiB (the kernel's "kB"). NotFound when the process or the line is missing.
absl::StatusOr<int64_t> ResidentKib(pid_t pid);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_RESIDENT_MEMORY_H_
