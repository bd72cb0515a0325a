// GrpcEchoProbe: call after call of the bare echo (bench/echo.proto), as a Probe to time: what
// gRPC alone costs for messages of a step's sizes, on a Stream call (as a streaming step) or as
// Unary calls (as a unary step).
#ifndef GYMRPC_BENCH_GRPC_ECHO_PROBE_H_
#define GYMRPC_BENCH_GRPC_ECHO_PROBE_H_

#include <grpcpp/grpcpp.h>

#include <cstddef>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "bench/grpc_echo_client.h"
#include "bench/interleave.h"
#include "echo.grpc.pb.h"

namespace gymrpc::bench {

class GrpcEchoProbe {
 public:
  enum class Mode { kStream, kUnary };

  // Connects to the echo server at `target` (opening the stream for kStream) and makes one call,
  // checked: its request serializes to `request_bytes`, its answer to `reply_bytes`.
  static absl::StatusOr<std::unique_ptr<GrpcEchoProbe>> Make(const std::string& target, Mode mode,
                                                             size_t request_bytes,
                                                             size_t reply_bytes);
  GrpcEchoProbe(const GrpcEchoProbe&) = delete;
  GrpcEchoProbe& operator=(const GrpcEchoProbe&) = delete;

  // One call timed, the same request every time. Refers to this object, which must outlive it.
  Probe probe();

 private:
  GrpcEchoProbe() = default;
  absl::Status Call();

  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<Echo::Stub> stub_;
  // Set for Mode::kStream.
  std::unique_ptr<EchoStream> stream_;
  EchoMessage request_;
  EchoMessage reply_;
};

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_GRPC_ECHO_PROBE_H_
