// SessionCall: serves one Session stream (proto/gymrpc/v1/env_service.proto) on the async API.
// It reads a request, answers it through EnvHandlers::SessionRequest, writes the answer, and
// only then reads the next one, so the answers keep the order of the requests and one stream
// never has two requests of its own in flight. All of it runs on the io thread of its queue.
//
// The client is identified when the stream opens (UNAUTHENTICATED ends it at once), and each
// request acts for that identity. Streams are counted against --max_streams and, per client,
// --max_streams_per_client (CallTracker).
//
// Requests arrive as bytes and are parsed here (request_bytes.h): one over --max_message_bytes,
// or bytes that are no SessionRequest, are refused inside the stream, which goes on, as any
// refused request is.
//
// Unread answers: a stream writes one answer at a time and reads no request while it does, and
// the server's HTTP/2 receive window stays at its initial size (no BDP probing, server/main.cc),
// so a client that writes requests and never reads the answers holds one answer and a window
// of requests on the server, then waits (back-pressure), rather than growing it without bound.
//
// Idle streams: one that has waited longer than the idle timeout for its next request (or its
// first) ends with DEADLINE_EXCEEDED when its io thread next sweeps (SweepIdle), so silent
// streams cannot keep every place of --max_streams.
//
// Draining: a stream is a long-lived call, so the server cannot wait for it to end. A request
// being answered counts as a call in flight (CallTracker) and finishes; a stream that is idle
// when draining starts, or that sends another request after it, ends with UNAVAILABLE.
#ifndef GYMRPC_SERVER_SESSION_CALL_H_
#define GYMRPC_SERVER_SESSION_CALL_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstddef>
#include <string>

#include "gymrpc/v1/env_service.grpc.pb.h"
#include "server/authenticator.h"
#include "server/call_tracker.h"
#include "server/completion_event.h"
#include "server/env_handlers.h"
#include "server/io_queue.h"
#include "server/metrics.h"
#include "server/raw_env_service.h"

namespace gymrpc::server {

// What a Session stream needs from the server; must outlive its streams.
struct SessionServices {
  RawEnvService& service;
  EnvHandlers& handlers;
  const Authenticator& authenticator;
  CallTracker& tracker;
  // The largest request a stream answers (--max_message_bytes).
  size_t max_request_bytes;
  // How long a stream may wait for a request (--stream_idle_timeout_seconds); zero: forever.
  std::chrono::milliseconds idle_timeout;
  // Counts the streams, their requests' latencies and their refusals; null: nothing is counted.
  ServerMetrics* metrics = nullptr;
};

class SessionCall {
 public:
  using Clock = std::chrono::steady_clock;

  // Awaits the next Session stream on `io` (unless the server is stopping).
  static void Await(IoQueue& io, const SessionServices& services);

  // Ends the stream with `status` if it is waiting for a request (a stream answering one ends
  // after the answer, at its next request).
  void EndIfIdle(const grpc::Status& status);
  // Ends the stream with DEADLINE_EXCEEDED if it has waited for a request since before
  // `now` - the idle timeout.
  void EndIfIdleSince(Clock::time_point now);

 private:
  SessionCall(IoQueue& io, const SessionServices& services);
  ~SessionCall();

  void OnStarted(bool ok);
  void OnRead(bool ok);
  void OnWritten(bool ok);
  void OnFinished(bool ok);

  void StartRead();
  // Parses and answers the request just read into response_; non-OK when the stream must end.
  grpc::Status Answer();
  // Ends the stream with `status`, once.
  void Finish(const grpc::Status& status);
  // Deletes the call once it is finished and no operation is in flight.
  void DeleteIfDone();

  IoQueue& io_;
  const SessionServices& services_;
  grpc::ServerContext context_;
  grpc::ServerAsyncReaderWriter<grpc::ByteBuffer, grpc::ByteBuffer> stream_;
  grpc::ByteBuffer request_bytes_;
  grpc::ByteBuffer response_bytes_;
  v1::SessionRequest request_;
  v1::SessionResponse response_;
  std::string caller_;  // the Authenticator's identity of the client, when the stream opens
  std::string handle_;  // bound by the first request
  Clock::time_point read_started_;
  MemberEvent<SessionCall> started_{this, &SessionCall::OnStarted};
  MemberEvent<SessionCall> read_{this, &SessionCall::OnRead};
  MemberEvent<SessionCall> written_{this, &SessionCall::OnWritten};
  MemberEvent<SessionCall> finished_{this, &SessionCall::OnFinished};
  bool live_ = false;  // a client opened the stream, and it counts against the limits
  bool reading_ = false;
  bool writing_ = false;
  bool finish_started_ = false;
  bool finish_done_ = false;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_SESSION_CALL_H_
