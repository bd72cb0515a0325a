#include "server/lease_call.h"

#include <string>
#include <utility>

#include "server/request_bytes.h"
#include "wire/convert.h"

namespace gymrpc::server {

void LeaseCall::Await(IoQueue& io, const LeaseServices& services) {
  if (!io.stopping()) new LeaseCall(io, services);
}

LeaseCall::LeaseCall(IoQueue& io, const LeaseServices& services)
    : io_(io), services_(services), writer_(&context_) {
  io_.CallBegins();
  // Before the call starts, as gRPC requires; its tag comes back only for a call that started.
  context_.AsyncNotifyWhenDone(done_.tag());
  services_.service.RequestLease(&context_, &request_bytes_, &writer_, io_.queue(), io_.queue(),
                                 started_.tag());
}

LeaseCall::~LeaseCall() {
  if (live_) io_.leases().erase(this);
  io_.CallEnds();
}

void LeaseCall::OnStarted(bool ok) {
  // The server shut down before a call came (and the done tag will not come either).
  if (!ok) {
    delete this;
    return;
  }
  Await(io_, services_);
  live_ = true;
  io_.leases().insert(this);
  if (services_.tracker.draining()) return Finish(CallTracker::Unavailable());
  absl::StatusOr<std::string> caller = services_.authenticator.Identify(context_);
  if (!caller.ok()) {
    if (services_.metrics != nullptr) services_.metrics->Refused(Refusal::kAuthTokenFile, "");
    return Finish(wire::ToGrpcStatus(caller.status()));
  }
  v1::LeaseRequest request;
  const absl::Status parsed = ParseRequest(request_bytes_, services_.max_request_bytes, request);
  request_bytes_.Clear();
  if (!parsed.ok()) return Finish(wire::ToGrpcStatus(parsed));
  v1::LeaseResponse response;
  const absl::Status opened = services_.handlers.OpenLease(*caller, &response);
  if (!opened.ok()) return Finish(wire::ToGrpcStatus(opened));
  lease_id_ = response.lease_id();
  // Set first, so that Finish ends the lease should its answer not serialize.
  if (const absl::Status serialized = SerializeResponse(response, &response_bytes_);
      !serialized.ok()) {
    return Finish(wire::ToGrpcStatus(serialized));
  }
  writing_ = true;
  writer_.Write(response_bytes_, written_.tag());
}

void LeaseCall::OnWritten(bool ok) {
  writing_ = false;
  if (finish_pending_) return StartFinish(pending_status_);
  // The client is gone before it read its lease: nothing can be made with it, so end it now.
  if (!ok) return Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the call broke"));
  // Otherwise the lease holds until the call is done (OnDone) or the drain ends it.
}

void LeaseCall::End(const grpc::Status& status) { Finish(status); }

void LeaseCall::OnDone(bool) {
  done_seen_ = true;
  // Cancelled (the client cancelled, or its connection went away), or finished by us.
  Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the lease's call ended"));
  DeleteIfDone();
}

void LeaseCall::Finish(const grpc::Status& status) {
  if (!lease_id_.empty()) {
    EnvHandlers& handlers = services_.handlers;
    std::string lease_id = std::move(lease_id_);
    lease_id_.clear();
    if (services_.slow_calls == nullptr) {
      handlers.EndLease(lease_id);
    } else {
      services_.slow_calls->Run([&handlers, lease_id] { handlers.EndLease(lease_id); });
    }
  }
  if (finish_started_ || finish_pending_) return;
  if (writing_) {
    finish_pending_ = true;
    pending_status_ = status;
    return;
  }
  StartFinish(status);
}

void LeaseCall::StartFinish(const grpc::Status& status) {
  finish_pending_ = false;
  finish_started_ = true;
  writer_.Finish(status, finished_.tag());
}

void LeaseCall::OnFinished(bool) {
  finish_done_ = true;
  DeleteIfDone();
}

void LeaseCall::DeleteIfDone() {
  if (finish_done_ && done_seen_ && !writing_) delete this;
}

}  // namespace gymrpc::server
