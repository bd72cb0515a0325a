// SessionStream: the client's end of a Session stream (proto/gymrpc/v1/env_service.proto):
// one request out, its answer back, each with a deadline. StreamingTransport
// (streaming_transport.h) carries an environment's calls on it when the environment is made
// with MakeOptions::streaming, which saves a round of call setup per step.
//
// The stream runs on a completion queue of its own that the calling thread drives: the answer
// is read by the thread that waits for it, with no hand-over from one of gRPC's threads, which
// would cost two thread wake-ups per step. So one thread at a time may use a SessionStream.
//
// A request the server refuses comes back as its status and the stream goes on. A stream that
// ends (the server shutting down, a broken connection) or misses a deadline (it is then
// cancelled, since its answer may still arrive) fails that call and every later one with the
// stream's status; the owner opens a new stream to go on.
#ifndef GYMRPC_CLIENT_CPP_SESSION_STREAM_H_
#define GYMRPC_CLIENT_CPP_SESSION_STREAM_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <optional>

#include "absl/status/status.h"
#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::client {

class SessionStream {
 public:
  // Opens a stream on `stub`'s channel.
  explicit SessionStream(v1::EnvService::Stub& stub);
  // Ends the stream (half-closing it, so the server finishes it cleanly, or cancelling it if
  // the server does not within a second) and waits for the end.
  ~SessionStream();
  SessionStream(const SessionStream&) = delete;
  SessionStream& operator=(const SessionStream&) = delete;

  // Sends `request` and waits up to `timeout` for its answer. The server's refusal of the
  // request is returned as its status; `response` holds the answer otherwise.
  absl::Status Call(const v1::SessionRequest& request, v1::SessionResponse* response,
                    std::chrono::milliseconds timeout);

  // The stream ended or was cancelled: every Call fails.
  bool broken() const { return ended_.has_value(); }

 private:
  // The operations in flight, one bit each; a bit is also the operation's tag.
  enum Operation : unsigned { kStart = 1, kWrite = 2, kRead = 4, kWritesDone = 8, kFinish = 16 };

  // Waits until none of `operations` is in flight, or `deadline` passes (then false).
  bool Await(unsigned operations, std::chrono::system_clock::time_point deadline);
  // Cancels the stream and waits for every operation in flight.
  void Cancel();
  // Asks for the stream's final status (no operation may be in flight), waits up to `deadline`
  // for it (cancelling the stream if it does not come) and releases the call: a server that is
  // shutting down waits for its calls to be released.
  grpc::Status Finish(std::chrono::system_clock::time_point deadline);

  grpc::CompletionQueue queue_;
  // Both null once the call is released.
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientAsyncReaderWriter<v1::SessionRequest, v1::SessionResponse>> stream_;
  unsigned in_flight_ = 0;
  // The operations that completed with ok == false.
  unsigned failed_ = 0;
  // Why every Call fails, once the stream is broken.
  std::optional<absl::Status> ended_;
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_SESSION_STREAM_H_
