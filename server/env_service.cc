#include "server/env_service.h"

#include "server/session_reactor.h"
#include "wire/convert.h"

namespace gymrpc::server {
template <typename Handler>
grpc::ServerUnaryReactor* EnvService::Serve(grpc::CallbackServerContext* context, Handler handler) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (!tracker_.Begin()) {
    reactor->Finish(CallTracker::Unavailable());
    return reactor;
  }
  reactor->Finish(wire::ToGrpcStatus(handler()));
  tracker_.End();
  return reactor;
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

grpc::ServerUnaryReactor* EnvService::VectorReset(grpc::CallbackServerContext* context,
                                                  const v1::VectorResetRequest* request,
                                                  v1::VectorResetResponse* response) {
  return Serve(context, [&] { return handlers_.VectorReset(*request, response); });
}

grpc::ServerUnaryReactor* EnvService::VectorStep(grpc::CallbackServerContext* context,
                                                 const v1::VectorStepRequest* request,
                                                 v1::VectorStepResponse* response) {
  return Serve(context, [&] { return handlers_.VectorStep(*request, response); });
}

grpc::ServerBidiReactor<v1::SessionRequest, v1::SessionResponse>* EnvService::Session(
    grpc::CallbackServerContext*) {
  return new SessionReactor(handlers_, tracker_);
}

}  // namespace gymrpc::server
