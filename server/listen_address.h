// ListenAddress: an address gymrpc-server listens on besides --host:--port, from its --listen
// flag: a Unix-domain socket (unix:PATH) for clients on the same machine, or another TCP
// address (HOST:PORT).
//
// A Unix socket carries the same gRPC (HTTP/2) as TCP, without the TCP/IP stack in between:
// on one machine a round trip costs less (bench/README.md has the figures), and who may connect
// is the socket file's permissions' business (its directory's, since the server creates the
// file with the process's umask). gRPC removes a stale socket file at the path before binding
// and the file when the server stops.
#ifndef GYMRPC_SERVER_LISTEN_ADDRESS_H_
#define GYMRPC_SERVER_LISTEN_ADDRESS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace gymrpc::server {

struct ListenAddress {
  // What grpc::ServerBuilder::AddListeningPort takes: "unix:PATH" or "HOST:PORT".
  std::string uri;
  bool unix_socket = false;
};

// The addresses of a comma-separated list: "unix:PATH" (PATH absolute, or relative to the
// working directory; "unix:///abs/path" is the same as "unix:/abs/path"), "HOST:PORT" or
// "[IPV6]:PORT" with PORT in [0, 65535], 0 letting the kernel pick. InvalidArgument naming the
// entry for an empty entry, a unix: without a path, or a TCP address without a host or a port.
absl::StatusOr<std::vector<ListenAddress>> ParseListenAddresses(absl::string_view list);

// How the listening line names `address` once it listens: its URI, with the port gRPC reports
// for a TCP address (the kernel's pick when it asked for 0).
std::string ListeningName(const ListenAddress& address, int selected_port);

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_LISTEN_ADDRESS_H_
