#include "bench/tcp_ping_pong.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "absl/strings/str_cat.h"

namespace gymrpc::bench {
namespace {

constexpr size_t kRequestHeaderBytes = 2 * sizeof(uint32_t);
constexpr size_t kReplyHeaderBytes = sizeof(uint32_t);
// Far above any message the benchmarks send; a larger length means a garbled stream.
constexpr uint32_t kMaxMessageBytes = 64 << 20;

absl::Status ErrnoError(const char* what) {
  return absl::InternalError(absl::StrCat(what, ": ", std::strerror(errno)));
}

// False on end of stream or error.
bool ReadFull(int fd, char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = read(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

bool WriteFull(int fd, const char* data, size_t size) {
  while (size > 0) {
    // MSG_NOSIGNAL: a peer that went away is an error here, not a SIGPIPE.
    const ssize_t n = send(fd, data, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

bool SetNoDelay(int fd) {
  const int one = 1;
  return setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one)) == 0;
}

sockaddr_in Loopback(int port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<uint16_t>(port));
  return address;
}

// InvalidArgument for a path longer than sun_path holds.
absl::StatusOr<sockaddr_un> UnixAddress(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.size() >= sizeof(address.sun_path)) {
    return absl::InvalidArgumentError(absl::StrCat("the socket path ", path, " is longer than ",
                                                   sizeof(address.sun_path) - 1, " bytes"));
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  return address;
}

}  // namespace

absl::StatusOr<std::unique_ptr<PingPongServer>> PingPongServer::StartUnix(const std::string& path) {
  absl::StatusOr<sockaddr_un> address = UnixAddress(path);
  if (!address.ok()) return address.status();
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return ErrnoError("socket");
  if (bind(fd, reinterpret_cast<const sockaddr*>(&*address), sizeof(*address)) != 0 ||
      listen(fd, 1) != 0) {
    absl::Status status = ErrnoError(absl::StrCat("bind/listen on ", path).c_str());
    close(fd);
    return status;
  }
  return std::unique_ptr<PingPongServer>(new PingPongServer(fd, 0, /*tcp=*/false));
}

absl::StatusOr<std::unique_ptr<PingPongServer>> PingPongServer::Start() {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return ErrnoError("socket");
  sockaddr_in address = Loopback(0);
  socklen_t length = sizeof(address);
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0 || listen(fd, 1) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    absl::Status status = ErrnoError("bind/listen on 127.0.0.1");
    close(fd);
    return status;
  }
  return std::unique_ptr<PingPongServer>(
      new PingPongServer(fd, ntohs(address.sin_port), /*tcp=*/true));
}

PingPongServer::PingPongServer(int listen_fd, int port, bool tcp)
    : listen_fd_(listen_fd), port_(port), tcp_(tcp), thread_([this] { Serve(); }) {}

PingPongServer::~PingPongServer() {
  {
    std::lock_guard<std::mutex> lock(connection_mutex_);
    stopping_ = true;
    if (connection_fd_ >= 0) shutdown(connection_fd_, SHUT_RDWR);
  }
  // Wakes a blocked accept (Linux makes it fail with EINVAL).
  shutdown(listen_fd_, SHUT_RDWR);
  thread_.join();
  close(listen_fd_);
}

void PingPongServer::Serve() {
  while (!stopping_) {
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      return;
    }
    {
      std::lock_guard<std::mutex> lock(connection_mutex_);
      if (stopping_) {
        close(fd);
        return;
      }
      connection_fd_ = fd;
    }
    if (!tcp_ || SetNoDelay(fd)) ServeConnection(fd);
    std::lock_guard<std::mutex> lock(connection_mutex_);
    connection_fd_ = -1;
    close(fd);
  }
}

void PingPongServer::ServeConnection(int fd) {
  std::vector<char> payload;
  std::vector<char> reply;
  while (true) {
    uint32_t header[2];
    if (!ReadFull(fd, reinterpret_cast<char*>(header), kRequestHeaderBytes)) return;
    const uint32_t payload_bytes = header[0];
    const uint32_t reply_bytes = header[1];
    if (payload_bytes > kMaxMessageBytes || reply_bytes > kMaxMessageBytes) return;
    payload.resize(payload_bytes);
    if (!ReadFull(fd, payload.data(), payload.size())) return;
    // The reply is built once per size: the server should cost what a kernel round trip costs.
    if (reply.size() != kReplyHeaderBytes + reply_bytes) {
      reply.assign(kReplyHeaderBytes + reply_bytes, 'r');
      std::memcpy(reply.data(), &reply_bytes, kReplyHeaderBytes);
    }
    if (!WriteFull(fd, reply.data(), reply.size())) return;
  }
}

absl::StatusOr<std::unique_ptr<PingPongClient>> PingPongClient::Connect(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return ErrnoError("socket");
  const sockaddr_in address = Loopback(port);
  if (connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 ||
      !SetNoDelay(fd)) {
    absl::Status status = ErrnoError(absl::StrCat("connect to 127.0.0.1:", port).c_str());
    close(fd);
    return status;
  }
  return std::unique_ptr<PingPongClient>(new PingPongClient(fd));
}

absl::StatusOr<std::unique_ptr<PingPongClient>> PingPongClient::ConnectUnix(
    const std::string& path) {
  absl::StatusOr<sockaddr_un> address = UnixAddress(path);
  if (!address.ok()) return address.status();
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return ErrnoError("socket");
  if (connect(fd, reinterpret_cast<const sockaddr*>(&*address), sizeof(*address)) != 0) {
    absl::Status status = ErrnoError(absl::StrCat("connect to ", path).c_str());
    close(fd);
    return status;
  }
  return std::unique_ptr<PingPongClient>(new PingPongClient(fd));
}

PingPongClient::~PingPongClient() { close(fd_); }

absl::Status PingPongClient::RoundTrip(size_t request_bytes, size_t reply_bytes) {
  if (request_bytes > kMaxMessageBytes || reply_bytes > kMaxMessageBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("a ping-pong message is at most ", kMaxMessageBytes, " bytes"));
  }
  if (send_buffer_.size() != kRequestHeaderBytes + request_bytes ||
      receive_buffer_.size() != kReplyHeaderBytes + reply_bytes) {
    const uint32_t header[2] = {static_cast<uint32_t>(request_bytes),
                                static_cast<uint32_t>(reply_bytes)};
    send_buffer_.assign(kRequestHeaderBytes + request_bytes, 'p');
    std::memcpy(send_buffer_.data(), header, kRequestHeaderBytes);
    receive_buffer_.resize(kReplyHeaderBytes + reply_bytes);
  }
  // One write and one read: the reply's size is known, so the header need not be read alone.
  if (!WriteFull(fd_, send_buffer_.data(), send_buffer_.size())) return ErrnoError("send");
  if (!ReadFull(fd_, receive_buffer_.data(), receive_buffer_.size())) {
    return absl::InternalError("the ping-pong server closed the connection");
  }
  uint32_t received_bytes = 0;
  std::memcpy(&received_bytes, receive_buffer_.data(), kReplyHeaderBytes);
  if (received_bytes != reply_bytes) {
    return absl::InternalError(
        absl::StrCat("ping-pong reply of ", received_bytes, " bytes, expected ", reply_bytes));
  }
  return absl::OkStatus();
}

}  // namespace gymrpc::bench
