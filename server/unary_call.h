// UnaryCall: one unary RPC on the async API, answered inline by the io thread that receives it
// (a step takes microseconds; a hand-over to another thread would cost more than the step).
// Each call object first awaits the next call of its method; when one arrives, it makes the
// object that awaits the one after, answers, finishes and deletes itself. Its request and
// response live on an arena of the call's, freed at once with it: a vector step's response
// holds a Struct of infos per copy, and freeing them one by one was the largest cost of a
// 256-copy Taxi step.
#ifndef GYMRPC_SERVER_UNARY_CALL_H_
#define GYMRPC_SERVER_UNARY_CALL_H_

#include <google/protobuf/arena.h>
#include <grpcpp/grpcpp.h>

#include <functional>

#include "server/completion_event.h"
#include "server/io_queue.h"

namespace gymrpc::server {

// How to await and how to answer the calls of one method.
template <typename Request, typename Response>
struct UnaryMethod {
  // Asks gRPC for the next call of the method on `queue`, announced with `tag`.
  std::function<void(grpc::ServerContext*, Request*, grpc::ServerAsyncResponseWriter<Response>*,
                     grpc::ServerCompletionQueue* queue, void* tag)>
      await;
  // Fills the response; its status is the call's. The context has the client's metadata.
  std::function<grpc::Status(const grpc::ServerContext&, const Request&, Response*)> answer;
};

template <typename Request, typename Response>
class UnaryCall final : public CompletionEvent {
 public:
  // Awaits the next call of `method` on `io` (unless the server is stopping). `method` must
  // outlive the calls.
  static void Await(IoQueue& io, const UnaryMethod<Request, Response>& method) {
    if (!io.stopping()) new UnaryCall(io, method);
  }

  void Complete(bool ok) override {
    // Finished, or the server shut down before a call came.
    if (answered_ || !ok) {
      delete this;
      return;
    }
    Await(io_, method_);
    answered_ = true;
    const grpc::Status status = method_.answer(context_, *request_, response_);
    if (status.ok()) {
      responder_.Finish(*response_, status, tag());
    } else {
      responder_.FinishWithError(status, tag());
    }
  }

 private:
  UnaryCall(IoQueue& io, const UnaryMethod<Request, Response>& method)
      : io_(io), method_(method), responder_(&context_) {
    io_.CallBegins();
    method_.await(&context_, request_, &responder_, io_.queue(), tag());
  }
  ~UnaryCall() override { io_.CallEnds(); }

  IoQueue& io_;
  const UnaryMethod<Request, Response>& method_;
  grpc::ServerContext context_;
  google::protobuf::Arena arena_;
  Request* request_ = google::protobuf::Arena::CreateMessage<Request>(&arena_);
  Response* response_ = google::protobuf::Arena::CreateMessage<Response>(&arena_);
  grpc::ServerAsyncResponseWriter<Response> responder_;
  bool answered_ = false;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_UNARY_CALL_H_
