// EnvService: the gRPC callback-API service. Each unary RPC runs its handler inline on the
// gRPC thread that received it (environment steps take microseconds, and per-environment locks
// are held only for one step) and finishes the call with the handler's status; each Session
// stream is served by a SessionReactor.
//
// Draining (call_tracker.h): from StartDraining() on, new calls get UNAVAILABLE, which clients
// know to retry elsewhere, while the calls in flight finish; only then does the server shut
// gRPC down.
#ifndef GYMRPC_SERVER_ENV_SERVICE_H_
#define GYMRPC_SERVER_ENV_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include <chrono>

#include "gymrpc/v1/env_service.grpc.pb.h"
#include "server/call_tracker.h"
#include "server/env_handlers.h"

namespace gymrpc::server {

class EnvService final : public v1::EnvService::CallbackService {
 public:
  explicit EnvService(EnvHandlers& handlers) : handlers_(handlers) {}

  // New calls get UNAVAILABLE from now on.
  void StartDraining() { tracker_.StartDraining(); }
  // Waits until no call is in flight or `deadline` passes; true when none is.
  bool WaitForCallsInFlight(std::chrono::system_clock::time_point deadline) const {
    return tracker_.WaitForCallsInFlight(deadline);
  }

  grpc::ServerUnaryReactor* ListEnvs(grpc::CallbackServerContext* context,
                                     const v1::ListEnvsRequest* request,
                                     v1::ListEnvsResponse* response) override;
  grpc::ServerUnaryReactor* Make(grpc::CallbackServerContext* context,
                                 const v1::MakeRequest* request,
                                 v1::MakeResponse* response) override;
  grpc::ServerUnaryReactor* Reset(grpc::CallbackServerContext* context,
                                  const v1::ResetRequest* request,
                                  v1::ResetResponse* response) override;
  grpc::ServerUnaryReactor* Step(grpc::CallbackServerContext* context,
                                 const v1::StepRequest* request,
                                 v1::StepResponse* response) override;
  grpc::ServerUnaryReactor* Render(grpc::CallbackServerContext* context,
                                   const v1::RenderRequest* request,
                                   v1::RenderResponse* response) override;
  grpc::ServerUnaryReactor* Close(grpc::CallbackServerContext* context,
                                  const v1::CloseRequest* request,
                                  v1::CloseResponse* response) override;
  grpc::ServerUnaryReactor* GetTransitionModel(grpc::CallbackServerContext* context,
                                               const v1::GetTransitionModelRequest* request,
                                               v1::GetTransitionModelResponse* response) override;
  grpc::ServerUnaryReactor* VectorReset(grpc::CallbackServerContext* context,
                                        const v1::VectorResetRequest* request,
                                        v1::VectorResetResponse* response) override;
  grpc::ServerUnaryReactor* VectorStep(grpc::CallbackServerContext* context,
                                       const v1::VectorStepRequest* request,
                                       v1::VectorStepResponse* response) override;
  grpc::ServerBidiReactor<v1::SessionRequest, v1::SessionResponse>* Session(
      grpc::CallbackServerContext* context) override;

 private:
  // Runs `handler` (unless draining) and finishes the call with its status.
  template <typename Handler>
  grpc::ServerUnaryReactor* Serve(grpc::CallbackServerContext* context, Handler handler);

  EnvHandlers& handlers_;
  CallTracker tracker_;
};

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_ENV_SERVICE_H_
