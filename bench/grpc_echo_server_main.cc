// grpc_echo_server: the bare gRPC echo (bench/grpc_echo_server.h) as a process of its own, as
// gymrpc-server is when wire_latency_bench measures it. Listens on 127.0.0.1, a port the kernel
// picks, prints "grpc_echo_server listening on 127.0.0.1:PORT" and serves until SIGINT or
// SIGTERM; then exits 0. wire_latency_bench starts it (bench/echo_server_process.h).
#include <signal.h>

#include <cstdlib>
#include <iostream>

#include "bench/grpc_echo_server.h"

int main() {
  // Block the stop signals in every thread (gRPC's threads inherit this mask); main waits for
  // them with sigwait, so no handler runs in signal context.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  auto server = gymrpc::bench::GrpcEchoServer::Start();
  if (!server.ok()) {
    std::cerr << "grpc_echo_server: " << server.status() << "\n";
    return EXIT_FAILURE;
  }
  std::cout << "grpc_echo_server listening on 127.0.0.1:" << (*server)->port() << std::endl;
  int signal_number = 0;
  sigwait(&stop_signals, &signal_number);
  server->reset();
  return EXIT_SUCCESS;
}
