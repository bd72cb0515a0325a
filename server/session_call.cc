#include "server/session_call.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "server/request_bytes.h"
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
    services_.tracker.StreamClosed(caller_);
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
  // The tracker counts a refusal in the metrics, by the limit reached.
  if (grpc::Status opened = services_.tracker.StreamOpened(caller_); !opened.ok()) {
    return Finish(opened);
  }
  live_ = true;
  if (services_.metrics != nullptr) services_.metrics->StreamOpened();
  io_.sessions().insert(this);
  StartRead();
}

void SessionCall::EndIfIdle(const grpc::Status& status) {
  if (!writing_) Finish(status);
}

void SessionCall::EndIfIdleSince(Clock::time_point now) {
  if (services_.idle_timeout.count() <= 0 || !reading_ ||
      now - read_started_ <= services_.idle_timeout) {
    return;
  }
  Finish(grpc::Status(
      grpc::StatusCode::DEADLINE_EXCEEDED,
      absl::StrCat("this Session stream sent no request for ",
                   absl::FormatDuration(absl::FromChrono(services_.idle_timeout)),
                   " (--stream_idle_timeout_seconds) and was ended; open a new one to go on")));
}

void SessionCall::StartRead() {
  reading_ = true;
  read_started_ = Clock::now();
  stream_.Read(&request_bytes_, read_.tag());
}

void SessionCall::OnRead(bool ok) {
  reading_ = false;
  if (finish_started_) return DeleteIfDone();
  // The client closed its side (or the call is gone): the session is over.
  if (!ok) return Finish(grpc::Status::OK);
  if (!services_.tracker.Begin()) return Finish(CallTracker::Unavailable());
  if (grpc::Status status = Answer(); !status.ok()) {
    services_.tracker.End();
    return Finish(status);
  }
  writing_ = true;
  stream_.Write(response_bytes_, written_.tag());
}

grpc::Status SessionCall::Answer() {
  response_.Clear();
  ServerMetrics* const metrics = services_.metrics;
  const auto start = metrics != nullptr ? Clock::now() : Clock::time_point();
  absl::Status status = ParseRequest(request_bytes_, services_.max_request_bytes, request_);
  request_bytes_.Clear();
  if (status.ok()) {
    status = services_.handlers.SessionRequest(caller_, request_, &handle_, &response_);
    if (!status.ok()) return wire::ToGrpcStatus(status);
  } else {
    // A request too large or unreadable is refused as any other: inside the stream. What it
    // asked is unknown, so its latency counts as method "Session".
    request_.Clear();
    wire::StatusToProto(status, response_.mutable_error());
    if (metrics != nullptr && absl::IsResourceExhausted(status)) {
      metrics->Refused(Refusal::kMaxMessageBytes, caller_);
    }
  }
  if (metrics != nullptr) metrics->ObserveSessionRequest(request_, response_, Clock::now() - start);
  return wire::ToGrpcStatus(SerializeResponse(response_, &response_bytes_));
}

void SessionCall::OnWritten(bool ok) {
  writing_ = false;
  response_bytes_.Clear();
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
