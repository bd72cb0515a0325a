// SessionCall: serves one Session stream (proto/gymrpc/v1/env_service.proto) on the async API.
// It reads a request, answers it through EnvHandlers::SessionRequest, writes the answer, and
// only then reads the next one, so the answers keep the order of the requests and one stream
// never has two requests of its own in flight. All of it runs on the io thread of its queue.
//
// The client is identified when the stream opens (UNAUTHENTICATED ends it at once), and each
// request acts for that identity.
//
// Draining: a stream is a long-lived call, so the server cannot wait for it to end. A request
// being answered counts as a call in flight (CallTracker) and finishes; a stream that is idle
// when draining starts, or that sends another request after it, ends with UNAVAILABLE.
#ifndef GYMRPC_SERVER_SESSION_CALL_H_
#define GYMRPC_SERVER_SESSION_CALL_H_

#include <grpcpp/grpcpp.h>

#include <string>

#include "gymrpc/v1/env_service.grpc.pb.h"
#include "server/authenticator.h"
#include "server/call_tracker.h"
#include "server/completion_event.h"
#include "server/env_handlers.h"
#include "server/io_queue.h"
#include "server/metrics.h"

namespace gymrpc::server {

// What a Session stream needs from the server; must outlive its streams.
struct SessionServices {
  v1::EnvService::AsyncService& service;
  EnvHandlers& handlers;
  const Authenticator& authenticator;
  CallTracker& tracker;
  // Counts the streams, their requests' latencies and their refusals; null: nothing is counted.
  ServerMetrics* metrics = nullptr;
};

class SessionCall {
 public:
  // Awaits the next Session stream on `io` (unless the server is stopping).
  static void Await(IoQueue& io, const SessionServices& services);

  // Ends the stream with `status` if it is waiting for a request (a stream answering one ends
  // after the answer, at its next request).
  void EndIfIdle(const grpc::Status& status);

 private:
  SessionCall(IoQueue& io, const SessionServices& services);
  ~SessionCall();

  void OnStarted(bool ok);
  void OnRead(bool ok);
  void OnWritten(bool ok);
  void OnFinished(bool ok);

  void StartRead();
  // Ends the stream with `status`, once.
  void Finish(const grpc::Status& status);
  // Deletes the call once it is finished and no operation is in flight.
  void DeleteIfDone();

  IoQueue& io_;
  const SessionServices& services_;
  grpc::ServerContext context_;
  grpc::ServerAsyncReaderWriter<v1::SessionResponse, v1::SessionRequest> stream_;
  v1::SessionRequest request_;
  v1::SessionResponse response_;
  std::string caller_;  // the Authenticator's identity of the client, when the stream opens
  std::string handle_;  // bound by the first request
  MemberEvent<SessionCall> started_{this, &SessionCall::OnStarted};
  MemberEvent<SessionCall> read_{this, &SessionCall::OnRead};
  MemberEvent<SessionCall> written_{this, &SessionCall::OnWritten};
  MemberEvent<SessionCall> finished_{this, &SessionCall::OnFinished};
  bool live_ = false;  // a client opened the stream
  bool reading_ = false;
  bool writing_ = false;
  bool finish_started_ = false;
  bool finish_done_ = false;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_SESSION_CALL_H_
