// UnaryCall: one unary RPC on the async API, answered inline by the io thread that receives it
// (a step takes microseconds; a hand-over to another thread would cost more than the step), or,
// for a method that may take milliseconds, on the SlowCallPool. Each call object first awaits
// the next call of its method; when one arrives, it makes the object that awaits the one after,
// answers, finishes and deletes itself. Its request and response live on an arena of the
// call's, freed at once with it: a vector step's response holds a Struct of infos per copy, and
// freeing them one by one was the largest cost of a 256-copy Taxi step.
//
// A pooled method has as many calls awaited per queue as the pool has threads, and a call
// awaits the next one only once it is answered: the calls beyond wait in gRPC, which reads no
// more of them than HTTP/2 flow control lets in, rather than in the pool's queue, whole.
#ifndef GYMRPC_SERVER_UNARY_CALL_H_
#define GYMRPC_SERVER_UNARY_CALL_H_

#include <google/protobuf/arena.h>
#include <grpcpp/grpcpp.h>

#include <functional>
#include <type_traits>

#include "server/completion_event.h"
#include "server/io_queue.h"
#include "server/slow_call_pool.h"

namespace gymrpc::server {

// How to await and how to answer the calls of one method.
template <typename Request, typename Response>
struct UnaryMethod {
  // Asks gRPC for the next call of the method on `queue`, announced with `tag`.
  std::function<void(grpc::ServerContext*, Request*, grpc::ServerAsyncResponseWriter<Response>*,
                     grpc::ServerCompletionQueue* queue, void* tag)>
      await;
  // Fills the response; its status is the call's. The context has the client's metadata. The
  // request is the call's own, so the answer may consume it (a raw request's bytes are read).
  std::function<grpc::Status(const grpc::ServerContext&, Request&, Response*)> answer;
  // Where the answer runs when not on the io thread: a pool that outlives the calls, for a
  // method whose calls may take milliseconds.
  SlowCallPool* pool = nullptr;
};

template <typename Request, typename Response>
class UnaryCall final : public CompletionEvent {
 public:
  // Awaits the next call of `method` on `io` (unless the server is stopping). `method` must
  // outlive the calls.
  static void Await(IoQueue& io, const UnaryMethod<Request, Response>& method) {
    if (!io.stopping()) new UnaryCall(io, method);
  }
  // The calls of `method` awaited on a queue at once: one, or one per pool thread.
  static int Concurrency(const UnaryMethod<Request, Response>& method) {
    return method.pool == nullptr ? 1 : method.pool->threads();
  }

  void Complete(bool ok) override {
    // Finished, or the server shut down before a call came.
    if (answered_ || !ok) {
      delete this;
      return;
    }
    answered_ = true;
    if (method_.pool == nullptr) {
      Await(io_, method_);
      Answer();
    } else {
      method_.pool->Run([this] { Answer(); });
    }
  }

 private:
  UnaryCall(IoQueue& io, const UnaryMethod<Request, Response>& method)
      : io_(io), method_(method), responder_(&context_) {
    io_.CallBegins();
    method_.await(&context_, request_, &responder_, io_.queue(), tag());
  }
  ~UnaryCall() override { io_.CallEnds(); }

  // Messages on the arena, anything else (a raw call's bytes) by value on it.
  template <typename T>
  static T* New(google::protobuf::Arena* arena) {
    if constexpr (std::is_base_of_v<google::protobuf::MessageLite, T>) {
      return google::protobuf::Arena::CreateMessage<T>(arena);
    } else {
      return google::protobuf::Arena::Create<T>(arena);
    }
  }

  void Answer() {
    const grpc::Status status = method_.answer(context_, *request_, response_);
    // A pooled call awaits the next before it finishes: once finished it may be deleted at
    // any moment, and while it lives the queue cannot shut down under the new one.
    if (method_.pool != nullptr) Await(io_, method_);
    if (status.ok()) {
      responder_.Finish(*response_, status, tag());
    } else {
      responder_.FinishWithError(status, tag());
    }
  }

  IoQueue& io_;
  const UnaryMethod<Request, Response>& method_;
  grpc::ServerContext context_;
  google::protobuf::Arena arena_;
  Request* request_ = New<Request>(&arena_);
  Response* response_ = New<Response>(&arena_);
  grpc::ServerAsyncResponseWriter<Response> responder_;
  bool answered_ = false;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_UNARY_CALL_H_
