#include "client_cpp/env_transport.h"

#include <utility>

#include "client_cpp/streaming_transport.h"
#include "client_cpp/unary_transport.h"

namespace gymrpc::client {

std::unique_ptr<EnvTransport> MakeEnvTransport(bool streaming, v1::EnvService::Stub& stub,
                                               std::string handle,
                                               std::chrono::milliseconds timeout) {
  if (streaming) return std::make_unique<StreamingTransport>(stub, std::move(handle), timeout);
  return std::make_unique<UnaryTransport>(stub, std::move(handle), timeout);
}

}  // namespace gymrpc::client
