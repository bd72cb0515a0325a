#include "client_cpp/channel.h"

#include <grpcpp/support/client_interceptor.h>

#include <vector>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "common/text_file.h"

namespace gymrpc::client {
namespace {

namespace experimental = grpc::experimental;

// Adds the authorization header to a call's initial metadata. gRPC refuses call credentials on
// a channel without TLS, which is why this is an interceptor (the same with TLS and without).
class BearerTokenInterceptor final : public experimental::Interceptor {
 public:
  explicit BearerTokenInterceptor(const std::string& header) : header_(header) {}

  void Intercept(experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", header_});
    }
    methods->Proceed();
  }

 private:
  const std::string& header_;  // owned by the factory, which the channel keeps
};

class BearerTokenFactory final : public experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerTokenFactory(const std::string& token) : header_(absl::StrCat("Bearer ", token)) {}

  experimental::Interceptor* CreateClientInterceptor(experimental::ClientRpcInfo*) override {
    return new BearerTokenInterceptor(header_);
  }

 private:
  const std::string header_;
};

}  // namespace

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& target,
                                           const ChannelOptions& options) {
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!options.tls_root_certs.empty()) {
    credentials = grpc::SslCredentials({.pem_root_certs = options.tls_root_certs,
                                        .pem_private_key = options.tls_client_key,
                                        .pem_cert_chain = options.tls_client_cert});
  }
  if (options.auth_token.empty()) return grpc::CreateChannel(target, credentials);
  std::vector<std::unique_ptr<experimental::ClientInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<BearerTokenFactory>(options.auth_token));
  return experimental::CreateCustomChannelWithInterceptors(
      target, credentials, grpc::ChannelArguments(), std::move(interceptors));
}

absl::StatusOr<std::string> ReadPemFile(const std::string& path) { return ReadWholeFile(path); }

absl::StatusOr<std::string> ReadTokenFile(const std::string& path) {
  ASSIGN_OR_RETURN(std::vector<TokenLine> tokens, ReadTokenLines(path));
  if (tokens.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("the token file ", path, " has no token"));
  }
  return std::move(tokens.front().token);
}

}  // namespace gymrpc::client
