#include "client_cpp/remote_env.h"

#include "absl/strings/str_cat.h"
#include "client_cpp/reconnect.h"
#include "client_cpp/unary_call.h"
#include "common/status_macros.h"
#include "wire/convert.h"
#include "wire/results_convert.h"

namespace gymrpc::client {

absl::StatusOr<std::unique_ptr<RemoteEnv>> RemoteEnv::Make(std::shared_ptr<grpc::Channel> channel,
                                                           std::string_view env_id,
                                                           const Struct& kwargs,
                                                           MakeOptions options) {
  v1::MakeRequest request;
  request.set_env_id(std::string(env_id));
  wire::StructToProto(kwargs, request.mutable_kwargs());
  request.set_render_mode(options.render_mode);
  if (options.max_episode_steps) request.set_max_episode_steps(*options.max_episode_steps);
  auto stub = v1::EnvService::NewStub(channel);
  ASSIGN_OR_RETURN(v1::MakeResponse response, CallMake(*stub, request, options.timeout));
  ASSIGN_OR_RETURN(Space observation_space,
                   wire::SpaceFromProto(response.spec().observation_space()));
  ASSIGN_OR_RETURN(Space action_space, wire::SpaceFromProto(response.spec().action_space()));
  return std::unique_ptr<RemoteEnv>(
      new RemoteEnv(std::move(channel), std::move(options), std::move(request),
                    std::move(*response.mutable_handle()), std::move(*response.mutable_spec()),
                    std::move(observation_space), std::move(action_space)));
}

absl::StatusOr<std::unique_ptr<RemoteEnv>> RemoteEnv::Make(const std::string& target,
                                                           std::string_view env_id,
                                                           const Struct& kwargs,
                                                           MakeOptions options) {
  return Make(grpc::CreateChannel(target, grpc::InsecureChannelCredentials()), env_id, kwargs,
              std::move(options));
}

RemoteEnv::RemoteEnv(std::shared_ptr<grpc::Channel> channel, MakeOptions options,
                     v1::MakeRequest make_request, std::string handle, v1::EnvSpec spec,
                     Space observation_space, Space action_space)
    : channel_(std::move(channel)),
      stub_(v1::EnvService::NewStub(channel_)),
      options_(std::move(options)),
      make_request_(std::move(make_request)),
      handle_(std::move(handle)),
      spec_(std::move(spec)),
      observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)),
      transport_(MakeEnvTransport(options_.streaming, *stub_, handle_, options_.timeout)) {}

RemoteEnv::~RemoteEnv() {
  if (!closed_) Close().IgnoreError();
}

absl::Status RemoteEnv::CheckOpen() const {
  if (closed_) {
    return absl::FailedPreconditionError(
        absl::StrCat(spec_.id(), " was closed by this client; make a new environment"));
  }
  return absl::OkStatus();
}

absl::StatusOr<ResetResult> RemoteEnv::Reset(std::optional<uint64_t> seed, const Struct& options) {
  RETURN_IF_ERROR(CheckOpen());
  v1::ResetRequest request;
  if (seed) request.set_seed(*seed);
  wire::StructToProto(options, request.mutable_options());
  v1::ResetResponse response;
  RETURN_IF_ERROR(transport_->Reset(request, &response));
  return wire::ResetResultFromProto(response);
}

absl::StatusOr<StepResult> RemoteEnv::Step(const Tensor& action) {
  RETURN_IF_ERROR(CheckOpen());
  v1::StepRequest request;
  wire::TensorToProto(action, request.mutable_action());
  v1::StepResponse response;
  RETURN_IF_ERROR(transport_->Step(request, &response));
  return wire::StepResultFromProto(response);
}

absl::StatusOr<RenderFrame> RemoteEnv::Render() {
  RETURN_IF_ERROR(CheckOpen());
  v1::RenderRequest request;
  v1::RenderResponse response;
  RETURN_IF_ERROR(transport_->Render(request, &response));
  return wire::RenderFrameFromProto(std::move(response));
}

absl::Status RemoteEnv::Close() {
  if (closed_) return absl::OkStatus();
  transport_->End();  // A stream ends before the environment goes.
  closed_ = true;
  return CloseHandle(*stub_, handle_, options_.timeout);
}

absl::Status RemoteEnv::Reconnect() {
  RETURN_IF_ERROR(CheckOpen());
  transport_->End();  // A stream to a server that went away is broken anyway.
  ASSIGN_OR_RETURN(v1::MakeResponse response,
                   RemakeWhenServerAnswers(*channel_, *stub_, handle_, make_request_,
                                           options_.timeout, options_.reconnect));
  absl::StatusOr<Space> observation_space =
      wire::SpaceFromProto(response.spec().observation_space());
  absl::StatusOr<Space> action_space = wire::SpaceFromProto(response.spec().action_space());
  if (!observation_space.ok() || !action_space.ok() || *observation_space != observation_space_ ||
      *action_space != action_space_) {
    CloseHandle(*stub_, response.handle(), options_.timeout).IgnoreError();
    return absl::FailedPreconditionError(
        absl::StrCat("the server now offers ", spec_.id(), " with other spaces than ",
                     observation_space_.ToString(), " -> ", action_space_.ToString(),
                     "; make a new environment (and agent) for it"));
  }
  handle_ = std::move(*response.mutable_handle());
  spec_ = std::move(*response.mutable_spec());
  transport_->Rebind(handle_);
  return absl::OkStatus();
}

absl::StatusOr<TransitionModel> RemoteEnv::GetTransitionModel() {
  RETURN_IF_ERROR(CheckOpen());
  v1::GetTransitionModelRequest request;
  request.set_handle(handle_);
  v1::GetTransitionModelResponse response;
  RETURN_IF_ERROR(wire::FromGrpcStatus(
      stub_->GetTransitionModel(ContextWithTimeout(options_.timeout).get(), request, &response)));
  return wire::TransitionModelFromProto(response);
}

absl::StatusOr<std::vector<v1::EnvSpec>> ListEnvs(const std::shared_ptr<grpc::Channel>& channel,
                                                  std::chrono::milliseconds timeout) {
  v1::ListEnvsResponse response;
  RETURN_IF_ERROR(wire::FromGrpcStatus(v1::EnvService::NewStub(channel)->ListEnvs(
      ContextWithTimeout(timeout).get(), v1::ListEnvsRequest(), &response)));
  return std::vector<v1::EnvSpec>(response.envs().begin(), response.envs().end());
}

}  // namespace gymrpc::client
