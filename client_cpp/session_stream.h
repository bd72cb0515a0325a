// SessionStream: the client's end of a Session stream (proto/gymrpc/v1/env_service.proto):
// one request out, its answer back, each with a deadline. RemoteEnv uses it for Reset, Step and
// Render when made with MakeOptions::streaming, which saves a round of call setup per step.
//
// A request the server refuses comes back as its status and the stream goes on. A stream that
// ends (the server shutting down, a broken connection) or misses a deadline (it is then
// cancelled, since its answer may still arrive) fails that call and every later one with the
// stream's status; the owner opens a new stream to go on.
#ifndef GYMRPC_CLIENT_CPP_SESSION_STREAM_H_
#define GYMRPC_CLIENT_CPP_SESSION_STREAM_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include "absl/status/status.h"
#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::client {

class SessionStream final
    : public grpc::ClientBidiReactor<v1::SessionRequest, v1::SessionResponse> {
 public:
  // Opens a stream on `stub`'s channel.
  explicit SessionStream(v1::EnvService::Stub& stub);
  // Ends the stream (half-closing it, so the server finishes it cleanly) and waits for the end.
  ~SessionStream() override;
  SessionStream(const SessionStream&) = delete;
  SessionStream& operator=(const SessionStream&) = delete;

  // Sends `request` and waits up to `timeout` for its answer. The server's refusal of the
  // request is returned as its status; `response` holds the answer otherwise.
  absl::Status Call(const v1::SessionRequest& request, v1::SessionResponse* response,
                    std::chrono::milliseconds timeout);

  // The stream ended or was cancelled: every Call fails.
  bool broken() const;

  void OnWriteDone(bool ok) override;
  void OnReadDone(bool ok) override;
  void OnDone(const grpc::Status& status) override;

 private:
  // Lets the stream end (OnDone runs once no operation is pending); once. Not under mu_.
  void ReleaseHold();

  grpc::ClientContext context_;
  mutable std::mutex mu_;
  std::condition_variable changed_;
  bool write_done_ = false;
  bool read_done_ = false;
  bool read_ok_ = false;
  bool done_ = false;
  bool cancelled_ = false;
  bool hold_released_ = false;
  absl::Status final_status_;
};

// BoundSession: the Session stream of one environment as its client holds it: opened at the
// first call (and again after a stream broke), given the handle on its first request only.
class BoundSession {
 public:
  BoundSession(v1::EnvService::Stub& stub, std::string handle)
      : stub_(stub), handle_(std::move(handle)) {}

  // Sends `request` (its handle left empty) and waits up to `timeout` for the answer.
  absl::Status Call(v1::SessionRequest& request, v1::SessionResponse* response,
                    std::chrono::milliseconds timeout);
  // Ends the stream, if one is open.
  void End() { stream_.reset(); }

 private:
  v1::EnvService::Stub& stub_;
  const std::string handle_;
  std::unique_ptr<SessionStream> stream_;
  bool bound_ = false;  // the open stream knows the handle
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_SESSION_STREAM_H_
