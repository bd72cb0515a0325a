#include "bench/grpc_echo_server.h"

#include <chrono>
#include <string>
#include <utility>

#include "bench/echo_message.h"

namespace gymrpc::bench {
namespace {

// Makes `reply` the answer `request` asks for, or keeps it when it already is one (a stream
// answers every step with the same size, as the raw ping-pong's server does).
grpc::Status Answer(const EchoMessage& request, EchoMessage* reply) {
  if (reply->reply_bytes() == 0 && reply->ByteSizeLong() == request.reply_bytes()) {
    return grpc::Status::OK;
  }
  absl::StatusOr<EchoMessage> sized = SizedEchoMessage(request.reply_bytes());
  if (!sized.ok()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, std::string(sized.status().message()));
  }
  *reply = *std::move(sized);
  return grpc::Status::OK;
}

// One Stream call, like server/session_call.h without the session: read a request, write its
// answer, and only then read the next, so one operation at most is in flight.
class EchoStreamCall {
 public:
  // Awaits the next Stream call on `io` (unless the server is stopping).
  static void Await(server::IoQueue& io, Echo::AsyncService& service) {
    if (!io.stopping()) new EchoStreamCall(io, service);
  }

 private:
  EchoStreamCall(server::IoQueue& io, Echo::AsyncService& service)
      : io_(io), service_(service), stream_(&context_) {
    io_.CallBegins();
    service_.RequestStream(&context_, &stream_, io_.queue(), io_.queue(), started_.tag());
  }
  ~EchoStreamCall() { io_.CallEnds(); }

  void OnStarted(bool ok) {
    // The server shut down before a stream came.
    if (!ok) {
      delete this;
      return;
    }
    Await(io_, service_);
    stream_.Read(&request_, read_.tag());
  }
  void OnRead(bool ok) {
    // The client half-closed (or the call is gone).
    if (!ok) return Finish(grpc::Status::OK);
    const grpc::Status status = Answer(request_, &reply_);
    if (!status.ok()) return Finish(status);
    stream_.Write(reply_, written_.tag());
  }
  void OnWritten(bool ok) {
    if (!ok) return Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the stream broke"));
    stream_.Read(&request_, read_.tag());
  }
  void Finish(const grpc::Status& status) { stream_.Finish(status, finished_.tag()); }
  void OnFinished(bool) { delete this; }

  server::IoQueue& io_;
  Echo::AsyncService& service_;
  grpc::ServerContext context_;
  grpc::ServerAsyncReaderWriter<EchoMessage, EchoMessage> stream_;
  EchoMessage request_;
  EchoMessage reply_;
  server::MemberEvent<EchoStreamCall> started_{this, &EchoStreamCall::OnStarted};
  server::MemberEvent<EchoStreamCall> read_{this, &EchoStreamCall::OnRead};
  server::MemberEvent<EchoStreamCall> written_{this, &EchoStreamCall::OnWritten};
  server::MemberEvent<EchoStreamCall> finished_{this, &EchoStreamCall::OnFinished};
};

}  // namespace

absl::StatusOr<std::unique_ptr<GrpcEchoServer>> GrpcEchoServer::Start() {
  std::unique_ptr<GrpcEchoServer> echo(new GrpcEchoServer);
  grpc::ServerBuilder builder;
  // As gymrpc-server: a port of its own, not shared with another process (SO_REUSEPORT).
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &echo->port_);
  builder.RegisterService(&echo->service_);
  echo->io_ = std::make_unique<server::IoQueue>(builder.AddCompletionQueue());
  echo->server_ = builder.BuildAndStart();
  if (echo->server_ == nullptr || echo->port_ == 0) {
    return absl::InternalError("the echo server cannot listen on 127.0.0.1");
  }
  echo->unary_ = {
      .await =
          [service = &echo->service_](grpc::ServerContext* context, EchoMessage* request,
                                      grpc::ServerAsyncResponseWriter<EchoMessage>* responder,
                                      grpc::ServerCompletionQueue* queue, void* tag) {
            service->RequestUnary(context, request, responder, queue, queue, tag);
          },
      .answer = [](const grpc::ServerContext&, const EchoMessage& request,
                   EchoMessage* reply) { return Answer(request, reply); },
  };
  echo->io_thread_ = std::thread([echo = echo.get()] { echo->Serve(); });
  return echo;
}

void GrpcEchoServer::Serve() {
  EchoStreamCall::Await(*io_, service_);
  server::UnaryCall<EchoMessage, EchoMessage>::Await(*io_, unary_);
  while (io_->CompleteNext()) {
  }
}

GrpcEchoServer::~GrpcEchoServer() {
  if (server_ == nullptr) return;
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
  stop_alarm_.Set(io_->queue(), std::chrono::system_clock::now(), stop_.tag());
  io_thread_.join();
}

}  // namespace gymrpc::bench
