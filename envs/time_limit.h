// TimeLimit: truncates an episode after a number of steps, as Gymnasium's wrapper does.
#ifndef GYMRPC_ENVS_TIME_LIMIT_H_
#define GYMRPC_ENVS_TIME_LIMIT_H_

#include <memory>

#include "envs/env.h"

namespace gymrpc::envs {

class TimeLimit : public Env {
 public:
  TimeLimit(std::unique_ptr<Env> env, int max_episode_steps)
      : env_(std::move(env)), max_episode_steps_(max_episode_steps) {}

  const Space& observation_space() const override { return env_->observation_space(); }
  const Space& action_space() const override { return env_->action_space(); }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override;
  // Sets `truncated` on the step that reaches the limit (even when it also terminates, as
  // Gymnasium does).
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override { return env_->Render(); }
  const TransitionModel* transition_model() const override { return env_->transition_model(); }
  bool has_transition_model() const override { return env_->has_transition_model(); }

  int elapsed_steps() const { return elapsed_steps_; }

 private:
  std::unique_ptr<Env> env_;
  int max_episode_steps_;
  int elapsed_steps_ = 0;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_TIME_LIMIT_H_
