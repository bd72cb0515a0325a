#include "rl/train/frame_stack_observation.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "common/tensor_value.h"

namespace gymrpc::train {
namespace {

absl::StatusOr<Space> StackedSpace(const Space& space, int stack_size) {
  if (stack_size < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("frame stacking needs a stack_size of at least 1, got ", stack_size));
  }
  absl::StatusOr<Space> stacked = BatchSpace(space, stack_size);
  if (!stacked.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "observations of ", space.ToString(), " cannot be stacked: ", stacked.status().message()));
  }
  return stacked;
}

}  // namespace

absl::StatusOr<FramePadding> ParseFramePadding(const std::string& name) {
  if (name == "reset") return FramePadding::kReset;
  if (name == "zero") return FramePadding::kZero;
  return absl::InvalidArgumentError(
      absl::StrCat("frame padding must be \"reset\" or \"zero\", got \"", name, "\""));
}

void FrameStack::Reset(const Tensor& observation) {
  const Tensor padding = padding_ == FramePadding::kReset
                             ? observation
                             : ZeroTensor(observation.dtype(), observation.shape());
  frames_.assign(static_cast<size_t>(stack_size_ - 1), padding);
  frames_.push_back(observation);
}

void FrameStack::Push(const Tensor& observation) {
  frames_.push_back(observation);
  frames_.pop_front();
}

Tensor FrameStack::Stacked() const {
  // The frames come from one space, so they always stack.
  return *StackTensors(std::vector<Tensor>(frames_.begin(), frames_.end()));
}

Tensor FrameStack::StackedWith(const Tensor& observation) const {
  std::vector<Tensor> frames(frames_.begin() + 1, frames_.end());
  frames.push_back(observation);
  return *StackTensors(frames);
}

absl::StatusOr<std::unique_ptr<FrameStackObservation>> FrameStackObservation::Make(
    std::unique_ptr<client::Env> env, int stack_size, FramePadding padding) {
  ASSIGN_OR_RETURN(Space space, StackedSpace(env->observation_space(), stack_size));
  return std::unique_ptr<FrameStackObservation>(
      new FrameStackObservation(std::move(env), std::move(space), stack_size, padding));
}

absl::StatusOr<ResetResult> FrameStackObservation::Reset(std::optional<uint64_t> seed,
                                                         const Struct& options) {
  ASSIGN_OR_RETURN(ResetResult result, env_->Reset(seed, options));
  frames_.Reset(result.observation);
  result.observation = frames_.Stacked();
  return result;
}

absl::StatusOr<StepResult> FrameStackObservation::Step(const Tensor& action) {
  ASSIGN_OR_RETURN(StepResult result, env_->Step(action));
  frames_.Push(result.observation);
  result.observation = frames_.Stacked();
  return result;
}

absl::StatusOr<std::unique_ptr<VectorFrameStackObservation>> VectorFrameStackObservation::Make(
    std::unique_ptr<client::VectorEnv> envs, int stack_size, FramePadding padding) {
  ASSIGN_OR_RETURN(Space space, StackedSpace(envs->single_observation_space(), stack_size));
  return std::unique_ptr<VectorFrameStackObservation>(
      new VectorFrameStackObservation(std::move(envs), std::move(space), stack_size, padding));
}

VectorFrameStackObservation::VectorFrameStackObservation(std::unique_ptr<client::VectorEnv> envs,
                                                         Space observation_space, int stack_size,
                                                         FramePadding padding)
    : envs_(std::move(envs)),
      observation_space_(std::move(observation_space)),
      frames_(static_cast<size_t>(envs_->num_envs()), FrameStack(stack_size, padding)),
      resetting_(static_cast<size_t>(envs_->num_envs()), false) {}

absl::StatusOr<Tensor> VectorFrameStackObservation::StackedObservations() const {
  std::vector<Tensor> rows;
  rows.reserve(frames_.size());
  for (const FrameStack& frames : frames_) rows.push_back(frames.Stacked());
  return StackTensors(rows);
}

absl::StatusOr<VectorResetResult> VectorFrameStackObservation::Reset(
    std::optional<uint64_t> seed, const Struct& options, const std::vector<bool>& mask) {
  ASSIGN_OR_RETURN(VectorResetResult result, envs_->Reset(seed, options, mask));
  for (int i = 0; i < num_envs(); ++i) {
    if (!mask.empty() && !mask[static_cast<size_t>(i)]) continue;
    frames_[static_cast<size_t>(i)].Reset(TensorRow(result.observations, i));
    resetting_[static_cast<size_t>(i)] = false;
  }
  ASSIGN_OR_RETURN(result.observations, StackedObservations());
  return result;
}

absl::StatusOr<VectorStepResult> VectorFrameStackObservation::Step(const Tensor& actions) {
  ASSIGN_OR_RETURN(VectorStepResult result, envs_->Step(actions));
  const AutoresetMode mode = autoreset_mode();
  const Space& single = envs_->single_observation_space();
  for (int i = 0; i < num_envs(); ++i) {
    const auto copy = static_cast<size_t>(i);
    FrameStack& frames = frames_[copy];
    const Tensor observation = TensorRow(result.observations, i);
    const bool ended = result.terminated[copy] || result.truncated[copy];
    if (resetting_[copy]) {
      frames.Reset(observation);  // NEXT_STEP: this step only reset the copy.
    } else if (mode == AutoresetMode::kSameStep && ended) {
      Struct& info = result.infos[copy];
      auto final_obs = info.find("final_obs");
      if (final_obs == info.end()) {
        return absl::DataLossError(
            absl::StrCat("copy ", i, " ended its episode without info[\"final_obs\"]"));
      }
      ASSIGN_OR_RETURN(Tensor last,
                       TensorFromValue(final_obs->second, observation.dtype(), single.shape()));
      final_obs->second = TensorToValue(frames.StackedWith(last));
      frames.Reset(observation);
    } else {
      frames.Push(observation);
    }
    resetting_[copy] = mode == AutoresetMode::kNextStep && ended;
  }
  ASSIGN_OR_RETURN(result.observations, StackedObservations());
  return result;
}

}  // namespace gymrpc::train
