// MakeChannel: a channel to a gymrpc-server with the credentials it asks for. RemoteEnv and
// RemoteVectorEnv take any channel; this one adds the server's token to every call, Session
// streams included.
#ifndef GYMRPC_CLIENT_CPP_CHANNEL_H_
#define GYMRPC_CLIENT_CPP_CHANNEL_H_

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace gymrpc::client {

struct ChannelOptions {
  // Sent as `authorization: Bearer <token>` metadata with every call, for a server started
  // with --auth_token_file. Empty: no token.
  std::string auth_token;
  // PEM certificates of the CAs that signed the server's certificate, for a server started
  // with --tls_cert_file: the channel then speaks TLS. Empty: plaintext.
  std::string tls_root_certs;
  // PEM certificate and key of this client, for a server started with --tls_client_ca_file
  // (mutual TLS); both or neither, and only with tls_root_certs.
  std::string tls_client_cert;
  std::string tls_client_key;
};

// A channel to `target` (host:port): plaintext TCP, or TLS with tls_root_certs.
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target,
                                           const ChannelOptions& options = {});

// The whole of a file (a PEM certificate or key); NotFound when it cannot be read.
absl::StatusOr<std::string> ReadPemFile(const std::string& path);

// The first token of a file in the server's --auth_token_file format (one per line, blank
// lines and '#' lines skipped); NotFound or InvalidArgument when there is none to read.
absl::StatusOr<std::string> ReadTokenFile(const std::string& path);

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_CHANNEL_H_
