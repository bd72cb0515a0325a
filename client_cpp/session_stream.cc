#include "client_cpp/session_stream.h"

#include "absl/strings/str_cat.h"
#include "wire/convert.h"

namespace gymrpc::client {

SessionStream::SessionStream(v1::EnvService::Stub& stub) {
  stub.async()->Session(&context_, this);
  // Held until the destructor half-closes the stream, so OnDone cannot run while no operation
  // is pending between two calls.
  AddHold();
  StartCall();
}

SessionStream::~SessionStream() {
  std::unique_lock lock(mu_);
  if (!hold_released_) {
    // Half-closes the stream: the server finishes it when it sees that. A server that does
    // not within a second is cancelled.
    lock.unlock();
    StartWritesDone();
    ReleaseHold();
    lock.lock();
    if (!changed_.wait_for(lock, std::chrono::seconds(1), [this] { return done_; })) {
      context_.TryCancel();
    }
  }
  changed_.wait(lock, [this] { return done_; });
}

void SessionStream::ReleaseHold() {
  {
    std::lock_guard lock(mu_);
    if (hold_released_) return;
    hold_released_ = true;
  }
  RemoveHold();
}

absl::Status SessionStream::Call(const v1::SessionRequest& request, v1::SessionResponse* response,
                                 std::chrono::milliseconds timeout) {
  std::unique_lock lock(mu_);
  if (done_ || cancelled_) {
    return final_status_.ok() ? absl::UnavailableError("the session stream ended") : final_status_;
  }
  write_done_ = false;
  read_done_ = false;
  lock.unlock();
  StartWrite(&request);
  StartRead(response);
  lock.lock();
  const bool answered =
      changed_.wait_for(lock, timeout, [this] { return (write_done_ && read_done_) || done_; });
  if (!answered) {
    // The answer may still arrive into `response`: cancel, and wait until the stream is over.
    cancelled_ = true;
    lock.unlock();
    context_.TryCancel();
    ReleaseHold();
    lock.lock();
    changed_.wait(lock, [this] { return read_done_ && write_done_; });
    final_status_ = absl::DeadlineExceededError(
        absl::StrCat("no answer from the session within ", timeout.count(),
                     " ms; the session stream was cancelled"));
    return final_status_;
  }
  if (!read_ok_) {
    // The server ended the stream; its status, which OnDone brings once the hold is gone, says
    // why.
    lock.unlock();
    ReleaseHold();
    lock.lock();
    changed_.wait(lock, [this] { return done_; });
    return final_status_.ok() ? absl::UnavailableError("the session stream ended") : final_status_;
  }
  if (response->has_error()) {
    return absl::Status(static_cast<absl::StatusCode>(response->error().code()),
                        response->error().message());
  }
  return absl::OkStatus();
}

bool SessionStream::broken() const {
  std::lock_guard lock(mu_);
  return done_ || cancelled_;
}

void SessionStream::OnWriteDone(bool) {
  std::lock_guard lock(mu_);
  write_done_ = true;
  changed_.notify_all();
}

void SessionStream::OnReadDone(bool ok) {
  std::lock_guard lock(mu_);
  read_done_ = true;
  read_ok_ = ok;
  changed_.notify_all();
}

void SessionStream::OnDone(const grpc::Status& status) {
  std::lock_guard lock(mu_);
  done_ = true;
  if (!cancelled_) final_status_ = wire::FromGrpcStatus(status);
  changed_.notify_all();
}

absl::Status BoundSession::Call(v1::SessionRequest& request, v1::SessionResponse* response,
                                std::chrono::milliseconds timeout) {
  if (stream_ == nullptr || stream_->broken()) {
    stream_ = std::make_unique<SessionStream>(stub_);
    bound_ = false;
  }
  // The stream is bound by its first request; later ones need not repeat the handle.
  if (!bound_) {
    switch (request.request_case()) {
      case v1::SessionRequest::kReset:
        request.mutable_reset()->set_handle(handle_);
        break;
      case v1::SessionRequest::kStep:
        request.mutable_step()->set_handle(handle_);
        break;
      case v1::SessionRequest::kRender:
        request.mutable_render()->set_handle(handle_);
        break;
      case v1::SessionRequest::kVectorReset:
        request.mutable_vector_reset()->set_handle(handle_);
        break;
      case v1::SessionRequest::kVectorStep:
        request.mutable_vector_step()->set_handle(handle_);
        break;
      case v1::SessionRequest::REQUEST_NOT_SET:
        break;
    }
  }
  const absl::Status status = stream_->Call(request, response, timeout);
  bound_ = !stream_->broken();
  return status;
}

}  // namespace gymrpc::client
