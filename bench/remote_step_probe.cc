#include "bench/remote_step_probe.h"

#include <cstdint>
#include <utility>

#include "common/rng.h"
#include "common/status_macros.h"
#include "gymrpc/v1/env_service.pb.h"
#include "wire/convert.h"
#include "wire/results_convert.h"

namespace gymrpc::bench {
namespace {

constexpr uint64_t kSeed = 42;
constexpr size_t kNumActions = 4096;

v1::StepResponse StepResponseOf(const StepResult& result) {
  v1::StepResponse response;
  wire::StepResultToProto(result, &response);
  return response;
}

}  // namespace

absl::StatusOr<std::unique_ptr<RemoteStepProbe>> RemoteStepProbe::Make(
    const std::string& target, const std::string& env_id, const client::MakeOptions& options) {
  ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> env,
                   client::RemoteEnv::Make(target, env_id, {}, options));
  Rng rng(kSeed);
  std::vector<Tensor> actions;
  actions.reserve(kNumActions);
  for (size_t i = 0; i < kNumActions; ++i) actions.push_back(env->action_space().Sample(rng));
  std::unique_ptr<RemoteStepProbe> probe(new RemoteStepProbe(std::move(env), std::move(actions)));

  RETURN_IF_ERROR(probe->env_->Reset(kSeed).status());
  const Tensor& action = probe->actions_[0];
  ASSIGN_OR_RETURN(StepResult first, probe->env_->Step(action));
  probe->next_action_ = 1;
  probe->episode_over_ = first.terminated || first.truncated;

  // As RemoteEnv sends them: a stream knows its handle after its first request.
  v1::StepRequest request;
  wire::TensorToProto(action, request.mutable_action());
  if (options.streaming) {
    v1::SessionRequest session_request;
    *session_request.mutable_step() = std::move(request);
    v1::SessionResponse session_response;
    *session_response.mutable_step() = StepResponseOf(first);
    probe->request_bytes_ = session_request.ByteSizeLong();
    probe->response_bytes_ = session_response.ByteSizeLong();
  } else {
    request.set_handle(probe->env_->handle());
    probe->request_bytes_ = request.ByteSizeLong();
    probe->response_bytes_ = StepResponseOf(first).ByteSizeLong();
  }
  return probe;
}

Probe RemoteStepProbe::probe() {
  return Probe{
      .prepare = [this]() -> absl::Status {
        if (!episode_over_) return absl::OkStatus();
        episode_over_ = false;
        return env_->Reset().status();
      },
      .run = [this]() -> absl::Status {
        ASSIGN_OR_RETURN(StepResult result, env_->Step(actions_[next_action_]));
        next_action_ = (next_action_ + 1) % actions_.size();
        episode_over_ = result.terminated || result.truncated;
        return absl::OkStatus();
      },
  };
}

}  // namespace gymrpc::bench
