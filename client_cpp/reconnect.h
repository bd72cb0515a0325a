// RemakeWhenServerAnswers: the waiting part of RemoteEnv::Reconnect and
// RemoteVectorEnv::Reconnect. After the server behind a channel went away (a restart, a crash, a
// broken connection), it tries, with a BackoffPolicy's waits between attempts, until the server
// answers, and makes the environment again from its original MakeRequest.
#ifndef GYMRPC_CLIENT_CPP_RECONNECT_H_
#define GYMRPC_CLIENT_CPP_RECONNECT_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <string>

#include "absl/status/statusor.h"
#include "client_cpp/backoff.h"
#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::client {

// Each attempt closes `old_handle` until the server has answered for it (a server that did not
// restart still holds the old environment, which would count against its limits until the
// idle timeout; a restarted one answers NOT_FOUND), then sends `request`; every call has
// `call_timeout`, cut to what is left of the policy's deadline. An attempt that fails with
// UNAVAILABLE (no server, or one draining) or DEADLINE_EXCEEDED (one not answering yet) is
// tried again after the next wait; any other failure (a server that refuses the environment) is
// returned as it is. DEADLINE_EXCEEDED, with the last failure, once the policy's deadline has
// passed; InvalidArgument for an invalid policy.
absl::StatusOr<v1::MakeResponse> RemakeWhenServerAnswers(grpc::Channel& channel,
                                                         v1::EnvService::Stub& stub,
                                                         const std::string& old_handle,
                                                         const v1::MakeRequest& request,
                                                         std::chrono::milliseconds call_timeout,
                                                         const BackoffPolicy& policy);

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_RECONNECT_H_
