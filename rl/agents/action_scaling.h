// BoxActionScaling: the map between a Box action space with finite bounds and the scaled space
// [-1, 1]^m in which the continuous-control agents (DDPG, TD3, SAC) act, keep their replay and
// feed their critics, as Stable-Baselines3 does:
//   a = low + (u + 1) / 2 * (high - low)          (clipped to the bounds)
//   u = 2 (a - low) / (high - low) - 1            (0 where high == low)
//
// Also the "scaling action" of the deterministic actors (DDPG, TD3): their tanh output t is
// multiplied by action_scale and clipped, u = clip(action_scale * t, -1, 1), so that a scale
// above 1 saturates the policy sooner (ApplyActionScale); the gradient through the clip is zero
// where it clips (ActionScaleBackward).
#ifndef GYMRPC_RL_AGENTS_ACTION_SCALING_H_
#define GYMRPC_RL_AGENTS_ACTION_SCALING_H_

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/nn/activation.h"

namespace gymrpc::agents {

class BoxActionScaling {
 public:
  // InvalidArgument, naming `agent`, unless `action_space` is a Box with finite bounds.
  static absl::StatusOr<BoxActionScaling> Make(const Space& action_space, const std::string& agent);

  // m, the number of action elements.
  int size() const { return static_cast<int>(low_.size()); }
  // action[i] <- low + (u[i] + 1) / 2 * (high - low), clipped to [low, high].
  void ToEnv(const float* u, double* action) const;
  // u[i] <- 2 (action[i] - low) / (high - low) - 1 (0 where high == low).
  void FromEnv(const Tensor& action, float* u) const;
  // The action for u as a tensor of the space's shape and dtype (float64 or else float32).
  Tensor ToTensor(const float* u) const;

 private:
  explicit BoxActionScaling(const Space& action_space);

  std::vector<double> low_;
  std::vector<double> high_;
  std::vector<int64_t> shape_;
  DType dtype_;
};

// u <- clip(action_scale * u, -1, 1), elementwise. With action_scale 1 a tanh output is left as
// it is.
template <typename T>
void ApplyActionScale(T action_scale, Eigen::Ref<nn::MatrixX<T>> u) {
  if (action_scale == T(1)) return;
  u = (action_scale * u.array()).cwiseMax(T(-1)).cwiseMin(T(1)).matrix();
}

// grad <- the gradient with respect to the unscaled output t, from grad, the gradient with
// respect to clip(action_scale * t, -1, 1): action_scale * grad where |action_scale * t| <= 1
// (PyTorch's clamp passes the gradient at the bounds), 0 where it clips.
template <typename T>
void ActionScaleBackward(T action_scale, const Eigen::Ref<const nn::MatrixX<T>>& t,
                         Eigen::Ref<nn::MatrixX<T>> grad) {
  if (action_scale == T(1)) return;
  grad =
      ((action_scale * t.array()).abs() <= T(1)).select(action_scale * grad.array(), T(0)).matrix();
}

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_ACTION_SCALING_H_
