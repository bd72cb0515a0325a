#include "server/env_handlers.h"

#include <mutex>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/message_text.h"
#include "common/status_macros.h"
#include "glog/logging.h"
#include "wire/convert.h"
#include "wire/results_convert.h"
#include "wire/spec_convert.h"

namespace gymrpc::server {
namespace {

// The spec of an environment as made: the registry's entry with the environment's own spaces.
void SpecToProto(const EnvSpec& spec, const envs::Env& env, std::optional<int> max_episode_steps,
                 v1::EnvSpec* proto) {
  wire::EnvSpecToProto(spec, env.observation_space(), env.action_space(),
                       env.has_transition_model(), max_episode_steps, proto);
}

// The environment of a session that holds one; FailedPrecondition for a vector environment.
absl::StatusOr<envs::Env*> SingleEnv(const Session& session, absl::string_view call) {
  if (session.env != nullptr) return session.env.get();
  return absl::FailedPreconditionError(absl::StrCat(
      "this handle is a vector environment of ", session.vector_env->num_envs(), " copies of ",
      session.env_id, ", which has no ", call, "; use VectorReset and VectorStep"));
}

// The vector environment of a session that holds one; FailedPrecondition otherwise.
absl::StatusOr<envs::VectorEnv*> VectorEnvOf(const Session& session, absl::string_view call) {
  if (session.vector_env != nullptr) return session.vector_env.get();
  return absl::FailedPreconditionError(
      absl::StrCat("this handle is one ", session.env_id,
                   ", not a vector environment; use Reset "
                   "and Step, or Make with num_envs for a vector environment to ",
                   call));
}

}  // namespace

EnvHandlers::EnvHandlers(const envs::Registry& registry, SessionStore& sessions, ThreadPool* pool,
                         int max_vector_copies, ServerMetrics* metrics)
    : registry_(registry),
      sessions_(sessions),
      leases_(sessions, sessions.max_sessions()),
      pool_(pool),
      max_vector_copies_(max_vector_copies),
      metrics_(metrics) {
  for (const EnvSpec* spec : registry_.List()) {
    // The spaces of an id depend on its kwargs; the listing shows those of the defaults.
    absl::StatusOr<std::unique_ptr<envs::Env>> env = registry_.Make(spec->id);
    if (!env.ok()) {
      LOG(ERROR) << spec->id << " cannot be made with its default kwargs: " << env.status();
      continue;
    }
    SpecToProto(*spec, **env, spec->max_episode_steps, listing_.add_envs());
  }
}

absl::Status EnvHandlers::ListEnvs(const std::string&, const v1::ListEnvsRequest&,
                                   v1::ListEnvsResponse* response) const {
  *response = listing_;
  return absl::OkStatus();
}

absl::Status EnvHandlers::Make(const std::string& caller, const v1::MakeRequest& request,
                               v1::MakeResponse* response) {
  if (request.env_id().empty()) {
    return absl::InvalidArgumentError(
        "env_id is empty: name an environment, e.g. \"Taxi-v3\" "
        "(ListEnvs lists them all)");
  }
  ASSIGN_OR_RETURN(const EnvSpec* spec, registry_.Find(request.env_id()));
  // Refused before the environment is made, not after.
  if (!request.lease_id().empty()) RETURN_IF_ERROR(leases_.Check(request.lease_id(), caller));
  std::optional<int> max_episode_steps = spec->max_episode_steps;
  if (request.has_max_episode_steps()) max_episode_steps = request.max_episode_steps();
  const Struct kwargs = wire::StructFromProto(request.kwargs());
  if (request.has_num_envs()) {
    return MakeVector(caller, request, *spec, kwargs, max_episode_steps, response);
  }
  if (request.autoreset_mode() != v1::AUTORESET_MODE_UNSPECIFIED) {
    return absl::InvalidArgumentError(
        "autoreset_mode applies to vector environments: set num_envs too, or leave it unset");
  }
  if (request.pack_infos()) {
    return absl::InvalidArgumentError(
        "pack_infos applies to vector environments: set num_envs too, or leave it false");
  }
  // Charged before anything is built, so that a Make over a budget costs nothing.
  ASSIGN_OR_RETURN(const int64_t held_bytes, registry_.HeldBytes(spec->id, kwargs));
  RETURN_IF_ERROR(sessions_.CheckRoom(caller, 1, held_bytes));
  ASSIGN_OR_RETURN(std::unique_ptr<envs::Env> env,
                   registry_.Make(spec->id, kwargs, request.render_mode(), max_episode_steps));
  SpecToProto(*spec, *env, max_episode_steps, response->mutable_spec());
  ASSIGN_OR_RETURN(std::string handle, sessions_.Add(spec->id, std::move(env), caller, held_bytes));
  RETURN_IF_ERROR(BindToLease(caller, request, handle));
  VLOG(1) << "made " << spec->id << " " << handle;
  response->set_handle(std::move(handle));
  return absl::OkStatus();
}

absl::Status EnvHandlers::BindToLease(const std::string& caller, const v1::MakeRequest& request,
                                      const std::string& handle) {
  if (request.lease_id().empty()) return absl::OkStatus();
  const absl::Status bound = leases_.Bind(request.lease_id(), caller, handle);
  if (!bound.ok()) sessions_.Remove(handle, caller).IgnoreError();
  return bound;
}

absl::Status EnvHandlers::OpenLease(const std::string& caller, v1::LeaseResponse* response) {
  absl::StatusOr<std::string> lease_id = leases_.Open(caller);
  // The table holds one lease per --max_envs environment: a full one is that limit's refusal.
  if (absl::IsResourceExhausted(lease_id.status()) && metrics_ != nullptr) {
    metrics_->Refused(Refusal::kMaxEnvs, caller);
  }
  RETURN_IF_ERROR(lease_id.status());
  response->set_lease_id(*std::move(lease_id));
  return absl::OkStatus();
}

void EnvHandlers::EndLease(const std::string& lease_id) { leases_.End(lease_id); }

absl::Status EnvHandlers::Reset(const std::string& caller, const v1::ResetRequest& request,
                                v1::ResetResponse* response) {
  return ResetHandle(caller, request.handle(), request, response);
}

absl::Status EnvHandlers::MakeVector(const std::string& caller, const v1::MakeRequest& request,
                                     const EnvSpec& spec, const Struct& kwargs,
                                     std::optional<int> max_episode_steps,
                                     v1::MakeResponse* response) {
  const int num_envs = request.num_envs();
  if (num_envs < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("num_envs must be at least 1 for a vector environment (leave it unset for "
                     "one environment), got ",
                     num_envs));
  }
  // Refused before the copies are made, not after.
  if (num_envs > max_vector_copies_) {
    if (metrics_ != nullptr) metrics_->Refused(Refusal::kMaxVectorCopies, caller);
    return absl::ResourceExhaustedError(
        absl::StrCat("num_envs ", num_envs, " exceeds the server's maximum of ", max_vector_copies_,
                     " copies per vector environment (--max_vector_copies); make several "
                     "vector environments, or ask for fewer copies"));
  }
  if (static_cast<size_t>(num_envs) > sessions_.max_sessions()) {
    if (metrics_ != nullptr) metrics_->Refused(Refusal::kMaxEnvs, caller);
    return absl::ResourceExhaustedError(
        absl::StrCat("num_envs ", num_envs, " exceeds the server's maximum of ",
                     sessions_.max_sessions(), " live environments (--max_envs)"));
  }
  if (!request.render_mode().empty()) {
    return absl::InvalidArgumentError(
        "vector environments do not render: leave render_mode empty, or make single "
        "environments to render");
  }
  ASSIGN_OR_RETURN(AutoresetMode mode, wire::AutoresetModeFromProto(request.autoreset_mode()));
  // Every copy costs what one environment does; charged before the copies are made.
  ASSIGN_OR_RETURN(const int64_t copy_bytes, registry_.HeldBytes(spec.id, kwargs));
  const int64_t held_bytes = copy_bytes * num_envs;
  RETURN_IF_ERROR(sessions_.CheckRoom(caller, static_cast<size_t>(num_envs), held_bytes));
  ASSIGN_OR_RETURN(
      std::unique_ptr<envs::VectorEnv> vector_env,
      envs::MakeVectorEnv(registry_, spec.id, num_envs, kwargs, max_episode_steps, mode, pool_));
  wire::EnvSpecToProto(spec, vector_env->single_observation_space(),
                       vector_env->single_action_space(),
                       /*has_transition_model=*/false, max_episode_steps, response->mutable_spec());
  ASSIGN_OR_RETURN(std::string handle, sessions_.Add(spec.id, std::move(vector_env), caller,
                                                     request.pack_infos(), held_bytes));
  RETURN_IF_ERROR(BindToLease(caller, request, handle));
  VLOG(1) << "made " << num_envs << " x " << spec.id << " " << handle;
  response->set_handle(std::move(handle));
  response->set_num_envs(num_envs);
  return absl::OkStatus();
}

absl::Status EnvHandlers::ResetHandle(const std::string& caller, const std::string& handle,
                                      const v1::ResetRequest& request,
                                      v1::ResetResponse* response) {
  ASSIGN_OR_RETURN(std::shared_ptr<Session> session, sessions_.Get(handle, caller));
  ASSIGN_OR_RETURN(envs::Env * env, SingleEnv(*session, "Reset"));
  const Struct options = wire::StructFromProto(request.options());
  const std::optional<uint64_t> seed =
      request.has_seed() ? std::optional<uint64_t>(request.seed()) : std::nullopt;
  std::lock_guard lock(session->mu);
  ASSIGN_OR_RETURN(ResetResult result, env->Reset(seed, options));
  wire::ResetResultToProto(result, response);
  return absl::OkStatus();
}

absl::Status EnvHandlers::Step(const std::string& caller, const v1::StepRequest& request,
                               v1::StepResponse* response) {
  return StepHandle(caller, request.handle(), request, response);
}

absl::Status EnvHandlers::StepHandle(const std::string& caller, const std::string& handle,
                                     const v1::StepRequest& request, v1::StepResponse* response) {
  ASSIGN_OR_RETURN(std::shared_ptr<Session> session, sessions_.Get(handle, caller));
  ASSIGN_OR_RETURN(envs::Env * env, SingleEnv(*session, "Step"));
  if (!request.has_action()) {
    return absl::InvalidArgumentError("action is missing: set StepRequest.action to a tensor");
  }
  ASSIGN_OR_RETURN(Tensor action, wire::TensorFromProto(request.action(), "action"));
  std::lock_guard lock(session->mu);
  ASSIGN_OR_RETURN(StepResult result, env->Step(action));
  if (session->metrics != nullptr) session->metrics->steps.Increment();
  wire::StepResultToProto(result, response);
  return absl::OkStatus();
}

absl::Status EnvHandlers::Render(const std::string& caller, const v1::RenderRequest& request,
                                 v1::RenderResponse* response) {
  return RenderHandle(caller, request.handle(), response);
}

absl::Status EnvHandlers::RenderHandle(const std::string& caller, const std::string& handle,
                                       v1::RenderResponse* response) {
  ASSIGN_OR_RETURN(std::shared_ptr<Session> session, sessions_.Get(handle, caller));
  ASSIGN_OR_RETURN(envs::Env * env, SingleEnv(*session, "Render"));
  std::lock_guard lock(session->mu);
  ASSIGN_OR_RETURN(RenderFrame frame, env->Render());
  wire::RenderFrameToProto(std::move(frame), response);
  return absl::OkStatus();
}

absl::Status EnvHandlers::Close(const std::string& caller, const v1::CloseRequest& request,
                                v1::CloseResponse*) {
  if (request.handle().empty()) {
    return absl::InvalidArgumentError("handle is empty: pass the handle that Make returned");
  }
  RETURN_IF_ERROR(sessions_.Remove(request.handle(), caller));
  leases_.Unbind(request.handle());
  VLOG(1) << "closed " << ShortForMessage(request.handle());
  return absl::OkStatus();
}

absl::Status EnvHandlers::GetTransitionModel(const std::string& caller,
                                             const v1::GetTransitionModelRequest& request,
                                             v1::GetTransitionModelResponse* response) {
  ASSIGN_OR_RETURN(std::shared_ptr<Session> session, sessions_.Get(request.handle(), caller));
  ASSIGN_OR_RETURN(envs::Env * env, SingleEnv(*session, "GetTransitionModel"));
  if (!env->has_transition_model()) {
    return absl::FailedPreconditionError(
        absl::StrCat(session->env_id,
                     " has no transition model (its spec says has_transition_model: false); "
                     "only discrete environments publish one"));
  }
  // Locked: the environment may build its model at this first call.
  std::lock_guard lock(session->mu);
  wire::TransitionModelToProto(*env->transition_model(), response);
  return absl::OkStatus();
}

absl::Status EnvHandlers::VectorReset(const std::string& caller,
                                      const v1::VectorResetRequest& request,
                                      v1::VectorResetResponse* response) {
  return VectorResetHandle(caller, request.handle(), request, response);
}

absl::Status EnvHandlers::VectorResetHandle(const std::string& caller, const std::string& handle,
                                            const v1::VectorResetRequest& request,
                                            v1::VectorResetResponse* response) {
  ASSIGN_OR_RETURN(std::shared_ptr<Session> session, sessions_.Get(handle, caller));
  ASSIGN_OR_RETURN(envs::VectorEnv * vector_env, VectorEnvOf(*session, "VectorReset"));
  const Struct options = wire::StructFromProto(request.options());
  const std::optional<uint64_t> seed =
      request.has_seed() ? std::optional<uint64_t>(request.seed()) : std::nullopt;
  const std::vector<bool> mask(request.reset_mask().begin(), request.reset_mask().end());
  const std::vector<bool>* reset_mask = mask.empty() ? nullptr : &mask;
  if (request.seeds_size() > 0 && seed.has_value()) {
    return absl::InvalidArgumentError(
        "VectorReset takes either seed (copy i with seed + i) or seeds (one per copy), not both");
  }
  const std::vector<uint64_t> seeds(request.seeds().begin(), request.seeds().end());
  std::lock_guard lock(session->mu);
  ASSIGN_OR_RETURN(VectorResetResult result,
                   seeds.empty() ? vector_env->Reset(seed, options, reset_mask)
                                 : vector_env->ResetEach(seeds, options, reset_mask));
  wire::VectorResetResultToProto(result, session->pack_infos, response);
  return absl::OkStatus();
}

absl::Status EnvHandlers::VectorStep(const std::string& caller,
                                     const v1::VectorStepRequest& request,
                                     v1::VectorStepResponse* response) {
  return VectorStepHandle(caller, request.handle(), request, response);
}

absl::Status EnvHandlers::VectorStepHandle(const std::string& caller, const std::string& handle,
                                           const v1::VectorStepRequest& request,
                                           v1::VectorStepResponse* response) {
  ASSIGN_OR_RETURN(std::shared_ptr<Session> session, sessions_.Get(handle, caller));
  ASSIGN_OR_RETURN(envs::VectorEnv * vector_env, VectorEnvOf(*session, "VectorStep"));
  if (!request.has_actions()) {
    return absl::InvalidArgumentError(
        "actions is missing: set VectorStepRequest.actions to a tensor of shape (num_envs, ...)");
  }
  ASSIGN_OR_RETURN(Tensor actions, wire::TensorFromProto(request.actions(), "actions"));
  std::lock_guard lock(session->mu);
  ASSIGN_OR_RETURN(VectorStepResult result, vector_env->Step(actions));
  if (session->metrics != nullptr) session->metrics->steps.Increment(vector_env->num_envs());
  wire::VectorStepResultToProto(result, session->pack_infos, response);
  return absl::OkStatus();
}

absl::Status EnvHandlers::SessionRequest(const std::string& caller,
                                         const v1::SessionRequest& request,
                                         std::string* bound_handle, v1::SessionResponse* response) {
  const std::string* named = nullptr;
  switch (request.request_case()) {
    case v1::SessionRequest::kReset:
      named = &request.reset().handle();
      break;
    case v1::SessionRequest::kStep:
      named = &request.step().handle();
      break;
    case v1::SessionRequest::kRender:
      named = &request.render().handle();
      break;
    case v1::SessionRequest::kVectorReset:
      named = &request.vector_reset().handle();
      break;
    case v1::SessionRequest::kVectorStep:
      named = &request.vector_step().handle();
      break;
    case v1::SessionRequest::REQUEST_NOT_SET:
      break;
  }
  if (bound_handle->empty()) {
    if (named == nullptr || named->empty()) {
      return absl::InvalidArgumentError(
          "the first request of a session names its environment: set the handle that Make "
          "returned in its request");
    }
    // A stream bound to a handle the caller cannot use would refuse every request after it.
    RETURN_IF_ERROR(sessions_.Get(*named, caller).status());
    *bound_handle = *named;
  }
  absl::Status status;
  if (named == nullptr) {
    status = absl::InvalidArgumentError(
        "empty session request: set one of reset, step, render, vector_reset or vector_step");
  } else if (!named->empty() && *named != *bound_handle) {
    status = absl::InvalidArgumentError(
        absl::StrCat("this session is bound to handle ", ShortForMessage(*bound_handle),
                     "; a request for handle ", ShortForMessage(*named),
                     " needs a session (or unary calls) of its own"));
  } else if (request.has_reset()) {
    status = ResetHandle(caller, *bound_handle, request.reset(), response->mutable_reset());
  } else if (request.has_step()) {
    status = StepHandle(caller, *bound_handle, request.step(), response->mutable_step());
  } else if (request.has_vector_reset()) {
    status = VectorResetHandle(caller, *bound_handle, request.vector_reset(),
                               response->mutable_vector_reset());
  } else if (request.has_vector_step()) {
    status = VectorStepHandle(caller, *bound_handle, request.vector_step(),
                              response->mutable_vector_step());
  } else {
    status = RenderHandle(caller, *bound_handle, response->mutable_render());
  }
  if (!status.ok()) {
    response->Clear();
    wire::StatusToProto(status, response->mutable_error());
  }
  return absl::OkStatus();
}

}  // namespace gymrpc::server
