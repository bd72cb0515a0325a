// What RemoteEnv and RemoteVectorEnv share about unary calls: a deadline per call, making an
// environment and closing a handle.
#ifndef GYMRPC_CLIENT_CPP_UNARY_CALL_H_
#define GYMRPC_CLIENT_CPP_UNARY_CALL_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::client {

// A context for one call, whose deadline is `timeout` from now.
std::unique_ptr<grpc::ClientContext> ContextWithTimeout(std::chrono::milliseconds timeout);

// The Make RPC, with the server's status.
absl::StatusOr<v1::MakeResponse> CallMake(v1::EnvService::Stub& stub,
                                          const v1::MakeRequest& request,
                                          std::chrono::milliseconds timeout);

// The Close RPC for `handle`, with the server's status.
absl::Status CloseHandle(v1::EnvService::Stub& stub, const std::string& handle,
                         std::chrono::milliseconds timeout);

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_UNARY_CALL_H_
