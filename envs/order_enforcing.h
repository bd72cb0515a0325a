// OrderEnforcing: the outermost wrapper of every made environment. It refuses what would leave
// an environment in an undefined state, before the environment sees it, so a refused call
// changes nothing:
//   - Step or Render before the first Reset, Step after the episode ended, Render of an
//     environment made without a render mode: FailedPrecondition;
//   - an action outside the action space (wrong dtype, shape, range, NaN, infinity):
//     InvalidArgument.
#ifndef GYMRPC_ENVS_ORDER_ENFORCING_H_
#define GYMRPC_ENVS_ORDER_ENFORCING_H_

#include <memory>
#include <string>
#include <vector>

#include "envs/env.h"

namespace gymrpc::envs {

class OrderEnforcing : public Env {
 public:
  // `render_mode` is the one the environment was made with ("" for none); `declared_modes` go
  // into the error message that tells the user which one to pick.
  OrderEnforcing(std::unique_ptr<Env> env, std::string render_mode,
                 std::vector<std::string> declared_modes)
      : env_(std::move(env)),
        render_mode_(std::move(render_mode)),
        declared_modes_(std::move(declared_modes)) {}

  const Space& observation_space() const override { return env_->observation_space(); }
  const Space& action_space() const override { return env_->action_space(); }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override;
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override;
  const TransitionModel* transition_model() const override { return env_->transition_model(); }

 private:
  enum class Phase { kNeedsReset, kRunning, kTerminated, kTruncated };

  std::unique_ptr<Env> env_;
  std::string render_mode_;
  std::vector<std::string> declared_modes_;
  Phase phase_ = Phase::kNeedsReset;
  int64_t episode_steps_ = 0;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_ORDER_ENFORCING_H_
