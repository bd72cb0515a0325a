// GrpcEchoServer: bench/echo.proto's Echo service on gRPC's async API, served the way
// gymrpc-server serves EnvService (server/env_server.h): one completion queue, and one io
// thread that answers every call inline, with the server's own call plumbing
// (server/io_queue.h, server/unary_call.h). Its calls cost what gRPC costs and nothing more: no
// conversion, session store or environment behind them. The gap between gymrpc's figures and
// the echo's is what gymrpc adds on top of gRPC.
#ifndef GYMRPC_BENCH_GRPC_ECHO_SERVER_H_
#define GYMRPC_BENCH_GRPC_ECHO_SERVER_H_

#include <grpcpp/alarm.h>
#include <grpcpp/grpcpp.h>

#include <memory>
#include <thread>

#include "absl/status/statusor.h"
#include "echo.grpc.pb.h"
#include "server/completion_event.h"
#include "server/io_queue.h"
#include "server/unary_call.h"

namespace gymrpc::bench {

class GrpcEchoServer {
 public:
  // Listens on 127.0.0.1, port 0 (the kernel picks one), and starts the io thread.
  static absl::StatusOr<std::unique_ptr<GrpcEchoServer>> Start();
  // Shuts gRPC down (cancelling what is still in flight after a second) and joins the thread.
  ~GrpcEchoServer();
  GrpcEchoServer(const GrpcEchoServer&) = delete;
  GrpcEchoServer& operator=(const GrpcEchoServer&) = delete;

  int port() const { return port_; }

 private:
  GrpcEchoServer() = default;
  // The io thread: awaits the first call of each method, then completes events until the queue
  // is shut down.
  void Serve();

  Echo::AsyncService service_;
  std::unique_ptr<server::IoQueue> io_;
  server::UnaryMethod<EchoMessage, EchoMessage> unary_;
  // Stopping runs on the io thread (through the alarm), which alone touches the queue's calls.
  server::FunctionEvent stop_{[this] { io_->Stop(); }};
  grpc::Alarm stop_alarm_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::thread io_thread_;
};

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_GRPC_ECHO_SERVER_H_
