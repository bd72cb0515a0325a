#include "server/authenticator.h"

#include <algorithm>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "common/text_file.h"

namespace gymrpc::server {
namespace {

constexpr absl::string_view kBearer = "Bearer ";

// Whether `a` equals `b`, in a time that depends on their lengths only, so that timing the
// refusals cannot find a token character by character.
bool ConstantTimeEquals(absl::string_view a, absl::string_view b) {
  unsigned char difference = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const unsigned char x = i < a.size() ? a[i] : 0;
    const unsigned char y = i < b.size() ? b[i] : 0;
    difference |= x ^ y;
  }
  return difference == 0;
}

}  // namespace

absl::StatusOr<Authenticator> Authenticator::FromTokenFile(const std::string& path) {
  ASSIGN_OR_RETURN(std::vector<TokenLine> lines, ReadTokenLines(path));
  if (lines.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("the token file ", path, " has no token: put one per line"));
  }
  std::vector<std::string> tokens;
  for (TokenLine& line : lines) {
    if (line.token.size() < kMinTokenLength) {
      return absl::InvalidArgumentError(absl::StrCat(
          "the token on line ", line.line, " of ", path, " is shorter than ", kMinTokenLength,
          " characters; use a long random one, e.g. from `openssl rand -hex 32`"));
    }
    tokens.push_back(std::move(line.token));
  }
  return Authenticator(std::move(tokens));
}

absl::StatusOr<std::string> Authenticator::Identify(const grpc::ServerContext& context) const {
  std::string certificate_name;
  if (!enabled()) {
    // The name gRPC verified: the certificate's subject alternative name, or its common name.
    const std::shared_ptr<const grpc::AuthContext> auth = context.auth_context();
    if (auth != nullptr && auth->IsPeerAuthenticated()) {
      const std::vector<grpc::string_ref> names = auth->GetPeerIdentity();
      if (!names.empty()) certificate_name.assign(names.front().data(), names.front().size());
    }
  }
  return Identify(context.client_metadata(), certificate_name);
}

absl::StatusOr<std::string> Authenticator::Identify(
    const std::multimap<grpc::string_ref, grpc::string_ref>& metadata,
    const std::string& certificate_name) const {
  if (!enabled()) {
    return certificate_name.empty() ? std::string()
                                    : absl::StrCat("certificate ", certificate_name);
  }
  const auto it = metadata.find("authorization");
  if (it == metadata.end()) {
    return absl::UnauthenticatedError(
        "this server needs a token: send `authorization: Bearer <token>` metadata with a token "
        "from its --auth_token_file");
  }
  const absl::string_view value(it->second.data(), it->second.size());
  if (!absl::StartsWith(value, kBearer)) {
    return absl::UnauthenticatedError("the authorization metadata must read `Bearer <token>`");
  }
  const absl::string_view token = value.substr(kBearer.size());
  // Every token is compared, whichever matches, for the same reason.
  size_t match = 0;
  for (size_t i = 0; i < tokens_.size(); ++i) {
    if (ConstantTimeEquals(token, tokens_[i])) match = i + 1;
  }
  if (match == 0) {
    return absl::UnauthenticatedError(
        "the bearer token is not one of this server's (--auth_token_file)");
  }
  return absl::StrCat("token ", match);
}

}  // namespace gymrpc::server
