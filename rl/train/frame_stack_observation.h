// FrameStackObservation: Gymnasium's wrapper of the same name (gymnasium.wrappers, 1.x), which
// gives an agent the last `stack_size` observations instead of the last one, so that a policy
// without memory sees how the state moves (a velocity from positions, a load from how the car
// answers its torque). The observation space becomes the stack of `stack_size` copies of the
// environment's (BatchSpace: Box(low, high, shape) -> Box of shape (stack_size, *shape),
// Discrete -> MultiDiscrete), oldest first. At reset the stack is padded with the reset
// observation ("reset", Gymnasium's default) or with zeros ("zero"), the newest entry being the
// reset observation either way.
//
// VectorFrameStackObservation does the same for each copy of a vector environment (Gymnasium
// has no vector version): a copy's stack starts again whenever the copy starts an episode, in
// every autoreset mode. In SAME_STEP mode a copy that ended returns its reset observation, and
// info["final_obs"] becomes the stack that ends with the final observation, so a learner still
// bootstraps from the stacked state where the episode was cut.
#ifndef GYMRPC_RL_TRAIN_FRAME_STACK_OBSERVATION_H_
#define GYMRPC_RL_TRAIN_FRAME_STACK_OBSERVATION_H_

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/env.h"
#include "client_cpp/vector_env.h"
#include "common/gym_types.h"
#include "common/space.h"

namespace gymrpc::train {

enum class FramePadding { kReset, kZero };

// "reset" or "zero"; InvalidArgument otherwise.
absl::StatusOr<FramePadding> ParseFramePadding(const std::string& name);

// The last stack_size observations of one episode.
class FrameStack {
 public:
  FrameStack(int stack_size, FramePadding padding) : stack_size_(stack_size), padding_(padding) {}

  // Starts an episode whose first observation is `observation`.
  void Reset(const Tensor& observation);
  // Appends `observation`, dropping the oldest.
  void Push(const Tensor& observation);
  // The frames, oldest first, as one tensor of shape (stack_size, *observation shape).
  Tensor Stacked() const;
  // What Stacked() would be after Push(observation), leaving the frames as they are.
  Tensor StackedWith(const Tensor& observation) const;

 private:
  int stack_size_;
  FramePadding padding_;
  std::deque<Tensor> frames_;
};

class FrameStackObservation final : public client::Env {
 public:
  // InvalidArgument for stack_size < 1 or an observation space that cannot be stacked
  // (MultiDiscrete).
  static absl::StatusOr<std::unique_ptr<FrameStackObservation>> Make(
      std::unique_ptr<client::Env> env, int stack_size,
      FramePadding padding = FramePadding::kReset);

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return env_->action_space(); }
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override;
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override { return env_->Render(); }
  absl::Status Close() override { return env_->Close(); }
  absl::Status Reconnect() override { return env_->Reconnect(); }

  client::Env& wrapped() { return *env_; }

 private:
  FrameStackObservation(std::unique_ptr<client::Env> env, Space observation_space, int stack_size,
                        FramePadding padding)
      : env_(std::move(env)),
        observation_space_(std::move(observation_space)),
        frames_(stack_size, padding) {}

  std::unique_ptr<client::Env> env_;
  Space observation_space_;
  FrameStack frames_;
};

class VectorFrameStackObservation final : public client::VectorEnv {
 public:
  // As FrameStackObservation::Make, for every copy of `envs`.
  static absl::StatusOr<std::unique_ptr<VectorFrameStackObservation>> Make(
      std::unique_ptr<client::VectorEnv> envs, int stack_size,
      FramePadding padding = FramePadding::kReset);

  int num_envs() const override { return envs_->num_envs(); }
  AutoresetMode autoreset_mode() const override { return envs_->autoreset_mode(); }
  const Space& single_observation_space() const override { return observation_space_; }
  const Space& single_action_space() const override { return envs_->single_action_space(); }
  absl::StatusOr<VectorResetResult> Reset(std::optional<uint64_t> seed, const Struct& options,
                                          const std::vector<bool>& mask) override;
  absl::StatusOr<VectorStepResult> Step(const Tensor& actions) override;
  absl::Status Reconnect() override { return envs_->Reconnect(); }

 private:
  VectorFrameStackObservation(std::unique_ptr<client::VectorEnv> envs, Space observation_space,
                              int stack_size, FramePadding padding);
  // The copies' stacks as one tensor of shape (num_envs, stack_size, *single shape).
  absl::StatusOr<Tensor> StackedObservations() const;

  std::unique_ptr<client::VectorEnv> envs_;
  Space observation_space_;
  std::vector<FrameStack> frames_;
  // NEXT_STEP mode: the copies whose last step ended an episode, so that this step's
  // observation is their reset observation.
  std::vector<bool> resetting_;
};

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_FRAME_STACK_OBSERVATION_H_
