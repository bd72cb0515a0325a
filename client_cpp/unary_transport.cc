#include "client_cpp/unary_transport.h"

#include "client_cpp/unary_call.h"
#include "wire/convert.h"

namespace gymrpc::client {

template <typename Request, typename Response>
absl::Status UnaryTransport::Call(Rpc<Request, Response> rpc, Request& request,
                                  Response* response) {
  request.set_handle(handle_);
  return wire::FromGrpcStatus((stub_.*rpc)(ContextWithTimeout(timeout_).get(), request, response));
}

absl::Status UnaryTransport::Reset(v1::ResetRequest& request, v1::ResetResponse* response) {
  return Call(&v1::EnvService::Stub::Reset, request, response);
}

absl::Status UnaryTransport::Step(v1::StepRequest& request, v1::StepResponse* response) {
  return Call(&v1::EnvService::Stub::Step, request, response);
}

absl::Status UnaryTransport::Render(v1::RenderRequest& request, v1::RenderResponse* response) {
  return Call(&v1::EnvService::Stub::Render, request, response);
}

absl::Status UnaryTransport::VectorReset(v1::VectorResetRequest& request,
                                         v1::VectorResetResponse* response) {
  return Call(&v1::EnvService::Stub::VectorReset, request, response);
}

absl::Status UnaryTransport::VectorStep(v1::VectorStepRequest& request,
                                        v1::VectorStepResponse* response) {
  return Call(&v1::EnvService::Stub::VectorStep, request, response);
}

}  // namespace gymrpc::client
