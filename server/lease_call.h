// LeaseCall: serves one Lease call (proto/gymrpc/v1/env_service.proto) on the async API. It
// opens a lease for the client, writes its id, and then only waits: for the client to cancel
// the call, for the client's connection to go away, or for the server to drain. Whichever comes
// first ends the lease, which closes the environments made with it (EnvHandlers::EndLease, on
// the slow-call pool). The rest runs on the io thread of its queue.
//
// A lease is not a call in flight for the drain (CallTracker): it would never finish by itself,
// so the drain ends it at once, with UNAVAILABLE, rather than waiting for it.
//
// Its request arrives as bytes and is parsed here (request_bytes.h), as every EnvService
// request is: bytes that are no LeaseRequest, or over --max_message_bytes, end the call with
// that error and open no lease.
#ifndef GYMRPC_SERVER_LEASE_CALL_H_
#define GYMRPC_SERVER_LEASE_CALL_H_

#include <grpcpp/grpcpp.h>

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
#include "server/slow_call_pool.h"

namespace gymrpc::server {

// What a Lease call needs from the server; must outlive its calls.
struct LeaseServices {
  RawEnvService& service;
  EnvHandlers& handlers;
  const Authenticator& authenticator;
  const CallTracker& tracker;
  // The largest request a call answers (--max_message_bytes).
  size_t max_request_bytes;
  // Where a lease's environments are closed, as Close closes one (slow_call_pool.h): freeing
  // them must not hold up the io thread's steps. Null: on the io thread.
  SlowCallPool* slow_calls = nullptr;
  // Counts the calls refused for want of a token; null: nothing is counted.
  ServerMetrics* metrics = nullptr;
};

class LeaseCall {
 public:
  // Awaits the next Lease call on `io` (unless the server is stopping).
  static void Await(IoQueue& io, const LeaseServices& services);

  // Ends the call with `status` (the drain's UNAVAILABLE), and with it the lease.
  void End(const grpc::Status& status);

 private:
  LeaseCall(IoQueue& io, const LeaseServices& services);
  ~LeaseCall();

  void OnStarted(bool ok);
  void OnWritten(bool ok);
  void OnFinished(bool ok);
  // The call is over: finished, or cancelled by the client or its connection's end.
  void OnDone(bool ok);

  // Ends the lease, once, and the call with `status`, once (after the write in flight, if any).
  void Finish(const grpc::Status& status);
  void StartFinish(const grpc::Status& status);
  // Deletes the call once every operation it started has come back.
  void DeleteIfDone();

  IoQueue& io_;
  const LeaseServices& services_;
  grpc::ServerContext context_;
  grpc::ByteBuffer request_bytes_;
  grpc::ByteBuffer response_bytes_;
  grpc::ServerAsyncWriter<grpc::ByteBuffer> writer_;
  std::string lease_id_;  // empty until the lease is open, and again once it ended
  MemberEvent<LeaseCall> started_{this, &LeaseCall::OnStarted};
  MemberEvent<LeaseCall> written_{this, &LeaseCall::OnWritten};
  MemberEvent<LeaseCall> finished_{this, &LeaseCall::OnFinished};
  MemberEvent<LeaseCall> done_{this, &LeaseCall::OnDone};
  bool live_ = false;  // a client opened the call
  bool writing_ = false;
  // Finish came while the write was in flight (gRPC allows one operation of the kind at a time):
  // it starts when the write is back.
  bool finish_pending_ = false;
  grpc::Status pending_status_;
  bool finish_started_ = false;
  bool finish_done_ = false;
  bool done_seen_ = false;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_LEASE_CALL_H_
