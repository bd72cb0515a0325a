#include "client_cpp/unary_call.h"

#include "common/status_macros.h"
#include "wire/convert.h"

namespace gymrpc::client {

std::unique_ptr<grpc::ClientContext> ContextWithTimeout(std::chrono::milliseconds timeout) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + timeout);
  return context;
}

absl::StatusOr<v1::MakeResponse> CallMake(v1::EnvService::Stub& stub,
                                          const v1::MakeRequest& request,
                                          std::chrono::milliseconds timeout) {
  v1::MakeResponse response;
  RETURN_IF_ERROR(
      wire::FromGrpcStatus(stub.Make(ContextWithTimeout(timeout).get(), request, &response)));
  return response;
}

absl::Status CloseHandle(v1::EnvService::Stub& stub, const std::string& handle,
                         std::chrono::milliseconds timeout) {
  v1::CloseRequest request;
  request.set_handle(handle);
  v1::CloseResponse response;
  return wire::FromGrpcStatus(stub.Close(ContextWithTimeout(timeout).get(), request, &response));
}

}  // namespace gymrpc::client
