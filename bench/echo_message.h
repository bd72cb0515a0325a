// EchoMessages of an exact serialized size, so that the bare echo's calls carry what a step's
// do (the sizes the raw round trip of the same figure mirrors).
#ifndef GYMRPC_BENCH_ECHO_MESSAGE_H_
#define GYMRPC_BENCH_ECHO_MESSAGE_H_

#include <cstddef>
#include <cstdint>

#include "absl/status/statusor.h"
#include "echo.pb.h"

namespace gymrpc::bench {

// A message asking for an answer of `reply_bytes` (0 for an answer) whose ByteSizeLong is
// `bytes`; InvalidArgument when no payload makes it exactly that (a size just above the
// message without payload, since a payload field costs at least 2 bytes).
absl::StatusOr<EchoMessage> SizedEchoMessage(size_t bytes, uint32_t reply_bytes = 0);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_ECHO_MESSAGE_H_
