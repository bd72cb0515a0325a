// The bare echo's client (bench/echo.proto), calling the way gymrpc's client calls
// gymrpc-server, so that the two figures differ only in what is behind the calls:
// - EchoStream as client_cpp/session_stream.h: a Stream call on a completion queue of its own
//   that the calling thread drives (no hand-over from one of gRPC's threads), a call's write and
//   read in flight together, under a deadline;
// - EchoUnaryCall as RemoteEnv's unary calls: the sync stub, a fresh context with a deadline.
#ifndef GYMRPC_BENCH_GRPC_ECHO_CLIENT_H_
#define GYMRPC_BENCH_GRPC_ECHO_CLIENT_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <optional>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "echo.grpc.pb.h"

namespace gymrpc::bench {

class EchoStream {
 public:
  // Opens a Stream call on `stub`'s channel and waits for it to start.
  static absl::StatusOr<std::unique_ptr<EchoStream>> Open(Echo::Stub& stub);
  // Half-closes the stream and waits for its end (cancelling it after a second).
  ~EchoStream();
  EchoStream(const EchoStream&) = delete;
  EchoStream& operator=(const EchoStream&) = delete;

  // Sends `request` and waits for its answer. A stream that ended or missed the deadline fails
  // this call and every later one.
  absl::Status Call(const EchoMessage& request, EchoMessage* reply);

 private:
  // The operations in flight, one bit each; a bit is also the operation's tag.
  enum Operation : unsigned { kStart = 1, kWrite = 2, kRead = 4, kWritesDone = 8, kFinish = 16 };
  static constexpr unsigned kAllOperations = 31;

  EchoStream() = default;
  // Waits until none of `operations` is in flight, or `deadline` passes (then false).
  bool Await(unsigned operations, std::chrono::system_clock::time_point deadline);
  // Cancels the call and waits for every operation in flight.
  void CancelAndWait();

  grpc::CompletionQueue queue_;
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientAsyncReaderWriter<EchoMessage, EchoMessage>> stream_;
  unsigned in_flight_ = 0;
  // The operations that completed with ok == false.
  unsigned failed_ = 0;
  // Why every Call fails, once the stream is broken.
  std::optional<absl::Status> broken_;
};

// One Unary call under a deadline.
absl::Status EchoUnaryCall(Echo::Stub& stub, const EchoMessage& request, EchoMessage* reply);

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_GRPC_ECHO_CLIENT_H_
