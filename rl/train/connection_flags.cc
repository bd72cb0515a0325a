#include "rl/train/connection_flags.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "common/status_macros.h"

namespace gymrpc::train {

std::set<std::string> ConnectionFlagNames() {
  return {"server", "auth_token_file", "tls_ca_file", "tls_cert_file", "tls_key_file"};
}

absl::StatusOr<std::vector<std::string>> ServersFromFlags(const CommandLine& flags) {
  const std::string text = flags.Get("server", "127.0.0.1:50051");
  std::vector<std::string> servers = absl::StrSplit(text, ',');
  for (const std::string& server : servers) {
    if (server.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--server=", text, ": expected HOST:PORT[,HOST:PORT...]"));
    }
  }
  return servers;
}

absl::StatusOr<client::ChannelOptions> ChannelOptionsFromFlags(const CommandLine& flags) {
  client::ChannelOptions options;
  if (const std::string token_file = flags.Get("auth_token_file"); !token_file.empty()) {
    ASSIGN_OR_RETURN(options.auth_token, client::ReadTokenFile(token_file));
  }
  if (const std::string ca_file = flags.Get("tls_ca_file"); !ca_file.empty()) {
    ASSIGN_OR_RETURN(options.tls_root_certs, client::ReadPemFile(ca_file));
  }
  const std::string cert_file = flags.Get("tls_cert_file");
  const std::string key_file = flags.Get("tls_key_file");
  if (cert_file.empty() != key_file.empty() ||
      (!cert_file.empty() && options.tls_root_certs.empty())) {
    return absl::InvalidArgumentError(
        "--tls_cert_file and --tls_key_file go together, and with --tls_ca_file");
  }
  if (!cert_file.empty()) {
    ASSIGN_OR_RETURN(options.tls_client_cert, client::ReadPemFile(cert_file));
    ASSIGN_OR_RETURN(options.tls_client_key, client::ReadPemFile(key_file));
  }
  return options;
}

}  // namespace gymrpc::train
