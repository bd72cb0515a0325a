// The flags that say how gymrpc-train and gymrpc-sweep reach their servers: --server (one
// HOST:PORT or a comma-separated list), a token (--auth_token_file) and TLS (--tls_ca_file,
// and --tls_cert_file with --tls_key_file for mutual TLS).
#ifndef GYMRPC_RL_TRAIN_CONNECTION_FLAGS_H_
#define GYMRPC_RL_TRAIN_CONNECTION_FLAGS_H_

#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/channel.h"
#include "rl/train/command_line.h"

namespace gymrpc::train {

// The names of the flags below, for FlagNames::tool.
std::set<std::string> ConnectionFlagNames();

// The servers of --server (127.0.0.1:50051 when absent); InvalidArgument for an empty entry.
absl::StatusOr<std::vector<std::string>> ServersFromFlags(const CommandLine& flags);

// The credentials the auth and TLS flags name, read from their files: NotFound for a file that
// cannot be read; InvalidArgument for a certificate without its key (or the reverse), or a
// client certificate without --tls_ca_file.
absl::StatusOr<client::ChannelOptions> ChannelOptionsFromFlags(const CommandLine& flags);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_CONNECTION_FLAGS_H_
