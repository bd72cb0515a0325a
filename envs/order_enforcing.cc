#include "envs/order_enforcing.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/status_macros.h"
#include "envs/kwargs.h"

namespace gymrpc::envs {

absl::StatusOr<ResetResult> OrderEnforcing::Reset(std::optional<uint64_t> seed,
                                                  const Struct& options) {
  RETURN_IF_ERROR(Kwargs::Validate(id_, reset_options_, options, ArgumentKind::kResetOption));
  ASSIGN_OR_RETURN(ResetResult result, env_->Reset(seed, options));
  phase_ = Phase::kRunning;
  episode_steps_ = 0;
  return result;
}

absl::StatusOr<StepResult> OrderEnforcing::Step(const Tensor& action) {
  switch (phase_) {
    case Phase::kNeedsReset:
      return absl::FailedPreconditionError(
          absl::StrCat(id_, ": Step called before Reset: call Reset to start an episode first"));
    case Phase::kTerminated:
    case Phase::kTruncated:
      return absl::FailedPreconditionError(
          absl::StrCat(id_, ": the episode already ended (",
                       phase_ == Phase::kTerminated ? "terminated" : "truncated", " after ",
                       episode_steps_, " steps): call Reset to start a new one"));
    case Phase::kRunning:
      break;
  }
  if (absl::Status invalid = env_->action_space().Validate(action, "action"); !invalid.ok()) {
    return absl::Status(invalid.code(), absl::StrCat(id_, ": ", invalid.message()));
  }
  ASSIGN_OR_RETURN(StepResult result, env_->Step(action));
  ++episode_steps_;
  if (result.terminated) {
    phase_ = Phase::kTerminated;
  } else if (result.truncated) {
    phase_ = Phase::kTruncated;
  }
  return result;
}

absl::StatusOr<RenderFrame> OrderEnforcing::Render() {
  if (render_mode_.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        id_, ": the environment was made without a render_mode, so it cannot render; make it with ",
        declared_modes_.empty()
            ? "a render mode (this one declares none)"
            : absl::StrCat("render_mode one of: ", absl::StrJoin(declared_modes_, ", "))));
  }
  if (phase_ == Phase::kNeedsReset) {
    return absl::FailedPreconditionError(
        absl::StrCat(id_, ": Render called before Reset: there is no state to draw until Reset"));
  }
  return env_->Render();
}

}  // namespace gymrpc::envs
