// SessionReactor: serves one Session stream (proto/gymrpc/v1/env_service.proto). It reads a
// request, answers it through EnvHandlers::SessionRequest, writes the answer, and only then
// reads the next one, so the answers keep the order of the requests and one stream never has
// two requests of its own in flight.
//
// Draining: a stream is a long-lived call, so the server cannot wait for it to end. A request
// being answered counts as a call in flight (CallTracker) and finishes; a stream that is idle
// when draining starts, or that sends another request after it, ends with UNAVAILABLE.
#ifndef GYMRPC_SERVER_SESSION_REACTOR_H_
#define GYMRPC_SERVER_SESSION_REACTOR_H_

#include <grpcpp/grpcpp.h>

#include <mutex>  // std::recursive_mutex
#include <string>

#include "gymrpc/v1/env_service.pb.h"
#include "server/call_tracker.h"
#include "server/env_handlers.h"

namespace gymrpc::server {

class SessionReactor final
    : public grpc::ServerBidiReactor<v1::SessionRequest, v1::SessionResponse> {
 public:
  // Starts reading; deletes itself when the stream is done.
  SessionReactor(EnvHandlers& handlers, CallTracker& tracker);

  // Ends the stream with `status` unless a request is being answered (then the stream ends
  // after its answer, at its next request).
  void EndIfIdle(const grpc::Status& status);

  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnDone() override;

 private:
  // Finishes the stream once. Needs mu_.
  void FinishLocked(const grpc::Status& status);

  EnvHandlers& handlers_;
  CallTracker& tracker_;
  // Recursive: gRPC may run a reaction inline from the Start* call that a reaction makes.
  std::recursive_mutex mu_;
  bool busy_ = false;  // a request is being answered and written
  bool finished_ = false;
  std::string handle_;  // bound by the first request
  v1::SessionRequest request_;
  v1::SessionResponse response_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_SESSION_REACTOR_H_
