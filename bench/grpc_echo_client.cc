#include "bench/grpc_echo_client.h"

#include <cstdint>
#include <string>

#include "absl/strings/str_cat.h"

namespace gymrpc::bench {
namespace {

// RemoteEnv's default deadline.
constexpr std::chrono::seconds kTimeout(10);

void* TagOf(unsigned operation) { return reinterpret_cast<void*>(uintptr_t{operation}); }

}  // namespace

absl::StatusOr<std::unique_ptr<EchoStream>> EchoStream::Open(Echo::Stub& stub) {
  std::unique_ptr<EchoStream> stream(new EchoStream);
  stream->stream_ = stub.PrepareAsyncStream(&stream->context_, &stream->queue_);
  stream->stream_->StartCall(TagOf(kStart));
  stream->in_flight_ = kStart;
  if (!stream->Await(kStart, std::chrono::system_clock::now() + kTimeout) || stream->failed_ != 0) {
    stream->broken_ = absl::UnavailableError("cannot open a Stream call to the echo server");
    return *stream->broken_;
  }
  return stream;
}

EchoStream::~EchoStream() {
  const auto deadline = std::chrono::system_clock::now() + std::chrono::seconds(1);
  // Half-closes: the server finishes the call when it reads that.
  if (!broken_.has_value()) {
    stream_->WritesDone(TagOf(kWritesDone));
    in_flight_ |= kWritesDone;
  }
  if (!Await(kAllOperations, deadline)) CancelAndWait();
  grpc::Status status;
  stream_->Finish(&status, TagOf(kFinish));
  in_flight_ |= kFinish;
  if (!Await(kFinish, deadline)) CancelAndWait();
  queue_.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (queue_.Next(&tag, &ok)) {
  }
}

absl::Status EchoStream::Call(const EchoMessage& request, EchoMessage* reply) {
  if (broken_.has_value()) return *broken_;
  stream_->Write(request, TagOf(kWrite));
  stream_->Read(reply, TagOf(kRead));
  in_flight_ |= kWrite | kRead;
  if (!Await(kWrite | kRead, std::chrono::system_clock::now() + kTimeout)) {
    // The answer may still arrive into `reply`: nothing may be pending when this returns.
    CancelAndWait();
    broken_ = absl::DeadlineExceededError(
        absl::StrCat("no answer from the echo stream within ", kTimeout.count(), " s"));
  } else if (failed_ != 0) {
    broken_ = absl::UnavailableError("the echo stream ended");
  }
  return broken_.value_or(absl::OkStatus());
}

bool EchoStream::Await(unsigned operations, std::chrono::system_clock::time_point deadline) {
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

void EchoStream::CancelAndWait() {
  context_.TryCancel();
  // A cancelled operation completes promptly, so this waits without a deadline.
  while (in_flight_ != 0) {
    void* tag = nullptr;
    bool ok = false;
    if (!queue_.Next(&tag, &ok)) break;
    in_flight_ &= ~static_cast<unsigned>(reinterpret_cast<uintptr_t>(tag));
  }
}

absl::Status EchoUnaryCall(Echo::Stub& stub, const EchoMessage& request, EchoMessage* reply) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + kTimeout);
  const grpc::Status status = stub.Unary(&context, request, reply);
  if (status.ok()) return absl::OkStatus();
  // absl and gRPC status codes share their numbers.
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()),
                      absl::StrCat("echo Unary: ", status.error_message()));
}

}  // namespace gymrpc::bench
