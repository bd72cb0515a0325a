// UnaryTransport: an EnvTransport that makes one unary RPC per call, each with its own deadline.
#ifndef GYMRPC_CLIENT_CPP_UNARY_TRANSPORT_H_
#define GYMRPC_CLIENT_CPP_UNARY_TRANSPORT_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <string>
#include <utility>

#include "client_cpp/env_transport.h"

namespace gymrpc::client {

class UnaryTransport final : public EnvTransport {
 public:
  UnaryTransport(v1::EnvService::Stub& stub, std::string handle, std::chrono::milliseconds timeout)
      : stub_(stub), handle_(std::move(handle)), timeout_(timeout) {}

  absl::Status Reset(v1::ResetRequest& request, v1::ResetResponse* response) override;
  absl::Status Step(v1::StepRequest& request, v1::StepResponse* response) override;
  absl::Status Render(v1::RenderRequest& request, v1::RenderResponse* response) override;
  absl::Status VectorReset(v1::VectorResetRequest& request,
                           v1::VectorResetResponse* response) override;
  absl::Status VectorStep(v1::VectorStepRequest& request,
                          v1::VectorStepResponse* response) override;
  void End() override {}
  void Rebind(std::string handle) override { handle_ = std::move(handle); }

 private:
  // The stub's blocking method for one RPC.
  template <typename Request, typename Response>
  using Rpc = grpc::Status (v1::EnvService::Stub::*)(grpc::ClientContext*, const Request&,
                                                     Response*);

  template <typename Request, typename Response>
  absl::Status Call(Rpc<Request, Response> rpc, Request& request, Response* response);

  v1::EnvService::Stub& stub_;
  std::string handle_;
  std::chrono::milliseconds timeout_;
};

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_UNARY_TRANSPORT_H_
