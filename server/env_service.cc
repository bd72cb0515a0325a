#include "server/env_service.h"

#include <thread>

#include "wire/convert.h"

namespace gymrpc::server {
template <typename Handler>
grpc::ServerUnaryReactor* EnvService::Serve(grpc::CallbackServerContext* context, Handler handler) {
  // Counted before the draining check, so WaitForCallsInFlight cannot miss a call that passed it.
  ++calls_in_flight_;
  const absl::Status status = draining_ ? absl::UnavailableError(
                                              "gymrpc-server is shutting down; retry on another "
                                              "server or once it is back")
                                        : handler();
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(wire::ToGrpcStatus(status));
  --calls_in_flight_;
  return reactor;
}

bool EnvService::WaitForCallsInFlight(std::chrono::system_clock::time_point deadline) const {
  while (calls_in_flight_ > 0) {
    if (std::chrono::system_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

grpc::ServerUnaryReactor* EnvService::ListEnvs(grpc::CallbackServerContext* context,
                                               const v1::ListEnvsRequest* request,
                                               v1::ListEnvsResponse* response) {
  return Serve(context, [&] { return handlers_.ListEnvs(*request, response); });
}

grpc::ServerUnaryReactor* EnvService::Make(grpc::CallbackServerContext* context,
                                           const v1::MakeRequest* request,
                                           v1::MakeResponse* response) {
  return Serve(context, [&] { return handlers_.Make(*request, response); });
}

grpc::ServerUnaryReactor* EnvService::Reset(grpc::CallbackServerContext* context,
                                            const v1::ResetRequest* request,
                                            v1::ResetResponse* response) {
  return Serve(context, [&] { return handlers_.Reset(*request, response); });
}

grpc::ServerUnaryReactor* EnvService::Step(grpc::CallbackServerContext* context,
                                           const v1::StepRequest* request,
                                           v1::StepResponse* response) {
  return Serve(context, [&] { return handlers_.Step(*request, response); });
}

grpc::ServerUnaryReactor* EnvService::Render(grpc::CallbackServerContext* context,
                                             const v1::RenderRequest* request,
                                             v1::RenderResponse* response) {
  return Serve(context, [&] { return handlers_.Render(*request, response); });
}

grpc::ServerUnaryReactor* EnvService::Close(grpc::CallbackServerContext* context,
                                            const v1::CloseRequest* request,
                                            v1::CloseResponse* response) {
  return Serve(context, [&] { return handlers_.Close(*request, response); });
}

grpc::ServerUnaryReactor* EnvService::GetTransitionModel(
    grpc::CallbackServerContext* context, const v1::GetTransitionModelRequest* request,
    v1::GetTransitionModelResponse* response) {
  return Serve(context, [&] { return handlers_.GetTransitionModel(*request, response); });
}

}  // namespace gymrpc::server
