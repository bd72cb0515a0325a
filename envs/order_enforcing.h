// OrderEnforcing: the outermost wrapper of every made environment. It refuses what would leave
// an environment in an undefined state, before the environment sees it, so a refused call
// changes nothing:
//   - Step or Render before the first Reset, Step after the episode ended, Render of an
//     environment made without a render mode: FailedPrecondition;
//   - reset options the spec does not declare, or of the wrong type, out of bounds, NaN or
//     infinite, and an action outside the action space (wrong dtype, shape, range, NaN,
//     infinity): InvalidArgument.
// Every message starts with the environment's id.
#ifndef GYMRPC_ENVS_ORDER_ENFORCING_H_
#define GYMRPC_ENVS_ORDER_ENFORCING_H_

#include <memory>
#include <string>
#include <vector>

#include "common/env_spec.h"
#include "envs/env.h"

namespace gymrpc::envs {

class OrderEnforcing : public Env {
 public:
  // `spec` is the made environment's: its id, the render modes to suggest when Render has none,
  // and the reset options to accept. `render_mode` is the one it was made with ("" for none).
  OrderEnforcing(std::unique_ptr<Env> env, const EnvSpec& spec, std::string render_mode)
      : env_(std::move(env)),
        id_(spec.id),
        declared_modes_(spec.render_modes),
        reset_options_(spec.reset_options),
        render_mode_(std::move(render_mode)) {}

  const Space& observation_space() const override { return env_->observation_space(); }
  const Space& action_space() const override { return env_->action_space(); }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override;
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override;
  const TransitionModel* transition_model() const override { return env_->transition_model(); }
  bool has_transition_model() const override { return env_->has_transition_model(); }

 private:
  enum class Phase { kNeedsReset, kRunning, kTerminated, kTruncated };

  std::unique_ptr<Env> env_;
  std::string id_;
  std::vector<std::string> declared_modes_;
  std::vector<KwargSpec> reset_options_;
  std::string render_mode_;
  Phase phase_ = Phase::kNeedsReset;
  int64_t episode_steps_ = 0;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_ORDER_ENFORCING_H_
