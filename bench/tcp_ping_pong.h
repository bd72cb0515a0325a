// A raw TCP ping-pong on loopback: the floor under any RPC's round trip, used as the baseline
// of the wire benchmarks. A server thread answers length-prefixed messages; a client sends one
// and waits for the answer. Both sides set TCP_NODELAY, as gRPC does, so a small message leaves
// at once instead of waiting for Nagle's algorithm. The same over a Unix-domain socket is the
// floor of a same-host call on one (gymrpc-server --listen=unix:PATH).
//
// Wire format. Request: u32 payload length, u32 reply length, payload. Reply: u32 reply length,
// reply. The reply length is the client's to choose, so a round trip can mirror an RPC whose
// request and response differ in size; with both equal it is a plain echo. Integers are in host
// byte order: both ends are this process.
#ifndef GYMRPC_BENCH_TCP_PING_PONG_H_
#define GYMRPC_BENCH_TCP_PING_PONG_H_

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gymrpc::bench {

// Listens on 127.0.0.1, port 0, and serves one connection at a time on its own thread.
class PingPongServer {
 public:
  static absl::StatusOr<std::unique_ptr<PingPongServer>> Start();
  // Listens on a Unix-domain socket at `path` instead (a file it creates; port() is 0).
  static absl::StatusOr<std::unique_ptr<PingPongServer>> StartUnix(const std::string& path);
  // Stops serving, also in the middle of a connection, and joins the thread.
  ~PingPongServer();
  PingPongServer(const PingPongServer&) = delete;
  PingPongServer& operator=(const PingPongServer&) = delete;

  int port() const { return port_; }

 private:
  PingPongServer(int listen_fd, int port, bool tcp);
  void Serve();
  // Answers messages on `fd` until the client closes it or the server stops.
  void ServeConnection(int fd);

  const int listen_fd_;
  const int port_;
  const bool tcp_;
  std::atomic<bool> stopping_{false};
  // Keeps the destructor from shutting down a descriptor the server thread is closing. Taken
  // around accept and close only, never per message.
  std::mutex connection_mutex_;
  // The connection being served, or -1; the destructor shuts it down to wake a blocked read.
  int connection_fd_ = -1;  // guarded by connection_mutex_
  std::thread thread_;
};

class PingPongClient {
 public:
  static absl::StatusOr<std::unique_ptr<PingPongClient>> Connect(int port);
  static absl::StatusOr<std::unique_ptr<PingPongClient>> ConnectUnix(const std::string& path);
  ~PingPongClient();
  PingPongClient(const PingPongClient&) = delete;
  PingPongClient& operator=(const PingPongClient&) = delete;

  // Sends `request_bytes` bytes of payload and waits for a reply of `reply_bytes`.
  absl::Status RoundTrip(size_t request_bytes, size_t reply_bytes);

 private:
  explicit PingPongClient(int fd) : fd_(fd) {}

  const int fd_;
  // Reused across round trips, so that a round trip allocates nothing.
  std::vector<char> send_buffer_;
  std::vector<char> receive_buffer_;
};

}  // namespace gymrpc::bench

#endif  // GYMRPC_BENCH_TCP_PING_PONG_H_
