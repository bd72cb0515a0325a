// EnvTransport: how one environment's calls travel to its server, chosen once when the
// environment is made (MakeOptions::streaming): unary RPCs (unary_transport.h), or one Session
// stream (streaming_transport.h). RemoteEnv and RemoteVectorEnv build each request and read each
// answer once, whichever way it travels; both ways give the same answers and errors.
#ifndef GYMRPC_CLIENT_CPP_ENV_TRANSPORT_H_
#define GYMRPC_CLIENT_CPP_ENV_TRANSPORT_H_

#include <chrono>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::client {

class EnvTransport {
 public:
  virtual ~EnvTransport() = default;

  // Each call sends `request` for the transport's environment (the transport sets the handle,
  // so the caller leaves it empty) and waits up to the transport's timeout for the answer: OK
  // with `response` filled, or the server's status. `request` may be left changed or emptied.
  virtual absl::Status Reset(v1::ResetRequest& request, v1::ResetResponse* response) = 0;
  virtual absl::Status Step(v1::StepRequest& request, v1::StepResponse* response) = 0;
  virtual absl::Status Render(v1::RenderRequest& request, v1::RenderResponse* response) = 0;
  virtual absl::Status VectorReset(v1::VectorResetRequest& request,
                                   v1::VectorResetResponse* response) = 0;
  virtual absl::Status VectorStep(v1::VectorStepRequest& request,
                                  v1::VectorStepResponse* response) = 0;

  // Ends the stream, if the transport has one open (before the environment is closed, or when
  // its server went away); the next call opens another.
  virtual void End() = 0;
  // The environment was made again under `handle` (Reconnect): later calls address it.
  virtual void Rebind(std::string handle) = 0;
};

// The unary transport, or with `streaming` the Session one, for the environment `handle` on
// `stub`'s server; every call has `timeout`. `stub` must outlive the transport.
std::unique_ptr<EnvTransport> MakeEnvTransport(bool streaming, v1::EnvService::Stub& stub,
                                               std::string handle,
                                               std::chrono::milliseconds timeout);

}  // namespace gymrpc::client

#endif  // GYMRPC_CLIENT_CPP_ENV_TRANSPORT_H_
