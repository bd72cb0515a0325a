#include "client_cpp/session_stream.h"

#include <cstdint>

#include "absl/strings/str_cat.h"
#include "wire/convert.h"

namespace gymrpc::client {

namespace {

void* TagOf(unsigned operation) { return reinterpret_cast<void*>(uintptr_t{operation}); }

}  // namespace

SessionStream::SessionStream(v1::EnvService::Stub& stub)
    : context_(std::make_unique<grpc::ClientContext>()),
      stream_(stub.PrepareAsyncSession(context_.get(), &queue_)) {
  stream_->StartCall(TagOf(kStart));
  in_flight_ = kStart;
}

SessionStream::~SessionStream() {
  const auto deadline = std::chrono::system_clock::now() + std::chrono::seconds(1);
  if (!ended_.has_value()) {
    // Half-closes the stream: the server finishes it when it sees that.
    if (!Await(kStart, deadline)) {
      Cancel();
    } else if ((failed_ & kStart) == 0) {
      stream_->WritesDone(TagOf(kWritesDone));
      in_flight_ |= kWritesDone;
      if (!Await(kWritesDone, deadline)) Cancel();
    }
  }
  if (context_ != nullptr) Finish(deadline);
  queue_.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (queue_.Next(&tag, &ok)) {
  }
}

bool SessionStream::Await(unsigned operations, std::chrono::system_clock::time_point deadline) {
  while ((in_flight_ & operations) != 0) {
    void* tag = nullptr;
    bool ok = false;
    if (queue_.AsyncNext(&tag, &ok, deadline) != grpc::CompletionQueue::GOT_EVENT) return false;
    const auto operation = static_cast<unsigned>(reinterpret_cast<uintptr_t>(tag));
    in_flight_ &= ~operation;
    if (!ok) failed_ |= operation;
  }
  return true;
}

void SessionStream::Cancel() {
  context_->TryCancel();
  // A cancelled operation completes promptly, so this waits without a deadline.
  while (in_flight_ != 0) {
    void* tag = nullptr;
    bool ok = false;
    if (!queue_.Next(&tag, &ok)) break;
    in_flight_ &= ~static_cast<unsigned>(reinterpret_cast<uintptr_t>(tag));
  }
}

grpc::Status SessionStream::Finish(std::chrono::system_clock::time_point deadline) {
  grpc::Status status;
  stream_->Finish(&status, TagOf(kFinish));
  in_flight_ |= kFinish;
  if (!Await(kFinish, deadline)) Cancel();
  stream_.reset();
  context_.reset();
  return status;
}

absl::Status SessionStream::Call(const v1::SessionRequest& request, v1::SessionResponse* response,
                                 std::chrono::milliseconds timeout) {
  if (ended_.has_value()) return *ended_;
  const auto deadline = std::chrono::system_clock::now() + timeout;
  bool answered = Await(kStart, deadline);
  if (answered && (failed_ & kStart) == 0) {
    stream_->Write(request, TagOf(kWrite));
    stream_->Read(response, TagOf(kRead));
    in_flight_ |= kWrite | kRead;
    answered = Await(kWrite | kRead, deadline);
  }
  if (!answered) {
    // The answer may still arrive into `response`: cancel, and wait until nothing is pending.
    Cancel();
    Finish(deadline);
    ended_ = absl::DeadlineExceededError(absl::StrCat("no answer from the session within ",
                                                      timeout.count(),
                                                      " ms; the session stream was cancelled"));
    return *ended_;
  }
  if (failed_ != 0) {
    // The server ended the stream (or the connection broke); the final status says why.
    const grpc::Status status = Finish(deadline);
    ended_ = status.ok() ? absl::UnavailableError("the session stream ended")
                         : wire::FromGrpcStatus(status);
    return *ended_;
  }
  if (response->has_error()) return wire::StatusFromProto(response->error());
  return absl::OkStatus();
}

}  // namespace gymrpc::client
