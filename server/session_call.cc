#include "server/session_call.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "wire/convert.h"

namespace gymrpc::server {

void SessionCall::Await(IoQueue& io, const SessionServices& services) {
  if (!io.stopping()) new SessionCall(io, services);
}

SessionCall::SessionCall(IoQueue& io, const SessionServices& services)
    : io_(io), services_(services), stream_(&context_) {
  io_.CallBegins();
  services_.service.RequestSession(&context_, &stream_, io_.queue(), io_.queue(), started_.tag());
}

SessionCall::~SessionCall() {
  if (live_) {
    io_.sessions().erase(this);
    services_.tracker.StreamClosed();
    if (services_.metrics != nullptr) services_.metrics->StreamClosed();
  }
  io_.CallEnds();
}

void SessionCall::OnStarted(bool ok) {
  // The server shut down before a stream came.
  if (!ok) {
    delete this;
    return;
  }
  Await(io_, services_);
  // A stream opened after draining started has nothing to wait for.
  if (services_.tracker.draining()) return Finish(CallTracker::Unavailable());
  // Identified first, so that clients without a token cannot take the streams' places.
  absl::StatusOr<std::string> caller = services_.authenticator.Identify(context_);
  if (!caller.ok()) {
    if (services_.metrics != nullptr) services_.metrics->Refused(Refusal::kAuthTokenFile, "");
    return Finish(wire::ToGrpcStatus(caller.status()));
  }
  caller_ = *std::move(caller);
  if (!services_.tracker.StreamOpened()) {
    if (services_.metrics != nullptr) services_.metrics->Refused(Refusal::kMaxStreams, caller_);
    return Finish(grpc::Status(
        grpc::StatusCode::RESOURCE_EXHAUSTED,
        absl::StrCat("the server has its maximum of ", services_.tracker.max_streams(),
                     " Session streams open (--max_streams); end streams you no longer use, or "
                     "use unary calls")));
  }
  live_ = true;
  if (services_.metrics != nullptr) services_.metrics->StreamOpened();
  io_.sessions().insert(this);
  StartRead();
}

void SessionCall::EndIfIdle(const grpc::Status& status) {
  if (!writing_) Finish(status);
}

void SessionCall::StartRead() {
  reading_ = true;
  stream_.Read(&request_, read_.tag());
}

void SessionCall::OnRead(bool ok) {
  reading_ = false;
  if (finish_started_) return DeleteIfDone();
  // The client closed its side (or the call is gone): the session is over.
  if (!ok) return Finish(grpc::Status::OK);
  if (!services_.tracker.Begin()) return Finish(CallTracker::Unavailable());
  response_.Clear();
  const auto start = services_.metrics != nullptr ? std::chrono::steady_clock::now()
                                                  : std::chrono::steady_clock::time_point();
  const absl::Status status =
      services_.handlers.SessionRequest(caller_, request_, &handle_, &response_);
  if (services_.metrics != nullptr && status.ok()) {
    services_.metrics->ObserveSessionRequest(request_, response_,
                                             std::chrono::steady_clock::now() - start);
  }
  if (!status.ok()) {
    services_.tracker.End();
    return Finish(wire::ToGrpcStatus(status));
  }
  writing_ = true;
  stream_.Write(response_, written_.tag());
}

void SessionCall::OnWritten(bool ok) {
  writing_ = false;
  services_.tracker.End();
  if (finish_started_) return DeleteIfDone();
  if (!ok) return Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the stream broke"));
  if (services_.tracker.draining()) return Finish(CallTracker::Unavailable());
  StartRead();
}

void SessionCall::Finish(const grpc::Status& status) {
  if (finish_started_) return;
  finish_started_ = true;
  stream_.Finish(status, finished_.tag());
}

void SessionCall::OnFinished(bool) {
  finish_done_ = true;
  DeleteIfDone();
}

void SessionCall::DeleteIfDone() {
  if (finish_done_ && !reading_ && !writing_) delete this;
}

}  // namespace gymrpc::server
