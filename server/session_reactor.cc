#include "server/session_reactor.h"

#include "wire/convert.h"

namespace gymrpc::server {

SessionReactor::SessionReactor(EnvHandlers& handlers, CallTracker& tracker)
    : handlers_(handlers), tracker_(tracker) {
  tracker_.AddSession(this);
  std::lock_guard lock(mu_);
  // A stream opened after draining started has nothing to wait for.
  if (tracker_.draining()) {
    FinishLocked(CallTracker::Unavailable());
  } else {
    StartRead(&request_);
  }
}

void SessionReactor::EndIfIdle(const grpc::Status& status) {
  std::lock_guard lock(mu_);
  if (!busy_) FinishLocked(status);
}

void SessionReactor::OnReadDone(bool ok) {
  std::lock_guard lock(mu_);
  if (finished_) return;
  // The client closed its side (or the call is gone): the session is over.
  if (!ok) return FinishLocked(grpc::Status::OK);
  if (!tracker_.Begin()) return FinishLocked(CallTracker::Unavailable());
  busy_ = true;
  response_.Clear();
  const absl::Status status = handlers_.SessionRequest(request_, &handle_, &response_);
  if (!status.ok()) {
    tracker_.End();
    busy_ = false;
    return FinishLocked(wire::ToGrpcStatus(status));
  }
  StartWrite(&response_);
}

void SessionReactor::OnWriteDone(bool ok) {
  std::lock_guard lock(mu_);
  tracker_.End();
  busy_ = false;
  if (finished_) return;
  if (!ok) return FinishLocked(grpc::Status(grpc::StatusCode::CANCELLED, "the stream broke"));
  if (tracker_.draining()) return FinishLocked(CallTracker::Unavailable());
  StartRead(&request_);
}

void SessionReactor::OnDone() {
  tracker_.RemoveSession(this);
  delete this;
}

void SessionReactor::FinishLocked(const grpc::Status& status) {
  if (finished_) return;
  finished_ = true;
  Finish(status);
}

}  // namespace gymrpc::server
