#include "envs/time_limit.h"

#include "common/status_macros.h"

namespace gymrpc::envs {

absl::StatusOr<ResetResult> TimeLimit::Reset(std::optional<uint64_t> seed, const Struct& options) {
  ASSIGN_OR_RETURN(ResetResult result, env_->Reset(seed, options));
  elapsed_steps_ = 0;
  return result;
}

absl::StatusOr<StepResult> TimeLimit::Step(const Tensor& action) {
  ASSIGN_OR_RETURN(StepResult result, env_->Step(action));
  if (++elapsed_steps_ >= max_episode_steps_) result.truncated = true;
  return result;
}

}  // namespace gymrpc::envs
