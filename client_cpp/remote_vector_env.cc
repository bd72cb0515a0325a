#include "client_cpp/remote_vector_env.h"

#include "absl/strings/str_cat.h"
#include "client_cpp/reconnect.h"
#include "client_cpp/unary_call.h"
#include "common/status_macros.h"
#include "wire/convert.h"
#include "wire/results_convert.h"

namespace gymrpc::client {

absl::StatusOr<std::unique_ptr<RemoteVectorEnv>> RemoteVectorEnv::Make(
    std::shared_ptr<grpc::Channel> channel, std::string_view env_id, int num_envs,
    const Struct& kwargs, VectorMakeOptions options) {
  v1::MakeRequest request;
  request.set_env_id(std::string(env_id));
  wire::StructToProto(kwargs, request.mutable_kwargs());
  request.set_num_envs(num_envs);
  request.set_autoreset_mode(wire::AutoresetModeToProto(options.autoreset_mode));
  // Packed infos cost a tensor per key rather than a Struct per copy; an old server ignores
  // the field and answers per copy, which UnpackInfos reads as well.
  request.set_pack_infos(true);
  if (options.max_episode_steps) request.set_max_episode_steps(*options.max_episode_steps);
  auto stub = v1::EnvService::NewStub(channel);
  ASSIGN_OR_RETURN(v1::MakeResponse response, CallMake(*stub, request, options.timeout));
  ASSIGN_OR_RETURN(Space single_observation,
                   wire::SpaceFromProto(response.spec().observation_space()));
  ASSIGN_OR_RETURN(Space single_action, wire::SpaceFromProto(response.spec().action_space()));
  ASSIGN_OR_RETURN(Space observation, BatchSpace(single_observation, response.num_envs()));
  ASSIGN_OR_RETURN(Space action, BatchSpace(single_action, response.num_envs()));
  return std::unique_ptr<RemoteVectorEnv>(new RemoteVectorEnv(
      std::move(channel), options, std::move(request), std::move(*response.mutable_handle()),
      response.num_envs(), std::move(*response.mutable_spec()), std::move(single_observation),
      std::move(single_action), std::move(observation), std::move(action)));
}

RemoteVectorEnv::RemoteVectorEnv(std::shared_ptr<grpc::Channel> channel, VectorMakeOptions options,
                                 v1::MakeRequest make_request, std::string handle, int num_envs,
                                 v1::EnvSpec spec, Space single_observation, Space single_action,
                                 Space observation, Space action)
    : channel_(std::move(channel)),
      stub_(v1::EnvService::NewStub(channel_)),
      options_(options),
      make_request_(std::move(make_request)),
      handle_(std::move(handle)),
      num_envs_(num_envs),
      spec_(std::move(spec)),
      single_observation_space_(std::move(single_observation)),
      single_action_space_(std::move(single_action)),
      observation_space_(std::move(observation)),
      action_space_(std::move(action)),
      transport_(MakeEnvTransport(options_.streaming, *stub_, handle_, options_.timeout)) {}

RemoteVectorEnv::~RemoteVectorEnv() {
  if (!closed_) Close().IgnoreError();
}

absl::Status RemoteVectorEnv::CheckOpen() const {
  if (closed_) {
    return absl::FailedPreconditionError(absl::StrCat(
        "this vector environment of ", spec_.id(), " was closed by this client; make a new one"));
  }
  return absl::OkStatus();
}

absl::StatusOr<VectorResetResult> RemoteVectorEnv::Reset(std::optional<uint64_t> seed,
                                                         const Struct& options,
                                                         const std::vector<bool>& mask) {
  RETURN_IF_ERROR(CheckOpen());
  v1::VectorResetRequest request;
  if (seed) request.set_seed(*seed);
  wire::StructToProto(options, request.mutable_options());
  request.mutable_reset_mask()->Add(mask.begin(), mask.end());
  v1::VectorResetResponse response;
  RETURN_IF_ERROR(transport_->VectorReset(request, &response));
  return wire::VectorResetResultFromProto(response, num_envs_);
}

absl::StatusOr<VectorStepResult> RemoteVectorEnv::Step(const Tensor& actions) {
  RETURN_IF_ERROR(CheckOpen());
  v1::VectorStepRequest request;
  wire::TensorToProto(actions, request.mutable_actions());
  v1::VectorStepResponse response;
  RETURN_IF_ERROR(transport_->VectorStep(request, &response));
  return wire::VectorStepResultFromProto(response, num_envs_);
}

absl::Status RemoteVectorEnv::Reconnect() {
  RETURN_IF_ERROR(CheckOpen());
  transport_->End();
  ASSIGN_OR_RETURN(v1::MakeResponse response,
                   RemakeWhenServerAnswers(*channel_, *stub_, handle_, make_request_,
                                           options_.timeout, options_.reconnect));
  absl::StatusOr<Space> single_observation =
      wire::SpaceFromProto(response.spec().observation_space());
  absl::StatusOr<Space> single_action = wire::SpaceFromProto(response.spec().action_space());
  if (response.num_envs() != num_envs_ || !single_observation.ok() || !single_action.ok() ||
      *single_observation != single_observation_space_ || *single_action != single_action_space_) {
    CloseHandle(*stub_, response.handle(), options_.timeout).IgnoreError();
    return absl::FailedPreconditionError(absl::StrCat(
        "the server now makes ", response.num_envs(), " copies of ", spec_.id(), " with spaces ",
        single_observation.ok() ? single_observation->ToString() : "(invalid)", " -> ",
        single_action.ok() ? single_action->ToString() : "(invalid)", ", not ", num_envs_, " with ",
        single_observation_space_.ToString(), " -> ", single_action_space_.ToString(),
        "; make a new vector environment for it"));
  }
  handle_ = std::move(*response.mutable_handle());
  spec_ = std::move(*response.mutable_spec());
  transport_->Rebind(handle_);
  return absl::OkStatus();
}

absl::Status RemoteVectorEnv::Close() {
  if (closed_) return absl::OkStatus();
  transport_->End();
  closed_ = true;
  return CloseHandle(*stub_, handle_, options_.timeout);
}

}  // namespace gymrpc::client
