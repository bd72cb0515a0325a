// Authenticator: who a call comes from. With a token file (--auth_token_file), a call must
// carry `authorization: Bearer <token>` metadata naming one of the file's tokens, or it is
// refused with UNAUTHENTICATED, and its identity is the token's place in the file ("token 2"),
// never the token itself, so it can be logged. Without one, a client that presented a TLS
// certificate (mutual TLS, --tls_client_ca_file) is that certificate's name ("certificate
// alice"), and any other caller the same anonymous client (""). The environments a call makes
// belong to its identity (session_store.h).
#ifndef GYMRPC_SERVER_AUTHENTICATOR_H_
#define GYMRPC_SERVER_AUTHENTICATOR_H_

#include <grpcpp/grpcpp.h>

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::server {

class Authenticator {
 public:
  // Tokens shorter than this are refused: they could be guessed.
  static constexpr size_t kMinTokenLength = 16;

  // No authentication: everyone is "".
  Authenticator() = default;
  // One token per line; blank lines and lines starting with '#' are skipped, and spaces around
  // a token are trimmed. NotFound for a file that cannot be read, InvalidArgument for one
  // without tokens or with a short one (the message names the line, never the token).
  static absl::StatusOr<Authenticator> FromTokenFile(const std::string& path);

  bool enabled() const { return !tokens_.empty(); }

  // The identity of the call's client; UNAUTHENTICATED for a missing, malformed or unknown
  // token.
  absl::StatusOr<std::string> Identify(const grpc::ServerContext& context) const;
  // The same from the call's metadata and the name on its client certificate (empty without
  // one).
  absl::StatusOr<std::string> Identify(
      const std::multimap<grpc::string_ref, grpc::string_ref>& metadata,
      const std::string& certificate_name = "") const;

 private:
  explicit Authenticator(std::vector<std::string> tokens) : tokens_(std::move(tokens)) {}

  std::vector<std::string> tokens_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_AUTHENTICATOR_H_
