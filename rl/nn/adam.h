// BasicAdam: the Adam optimizer over a BasicMlp's flat parameter and gradient vectors, and
// ClipGradNorm, global gradient-norm clipping.
//
// Adam is PyTorch's torch.optim.Adam (amsgrad=False, no weight decay), step t = 1, 2, ...:
//   m <- beta1 m + (1 - beta1) g
//   v <- beta2 v + (1 - beta2) g^2
//   p <- p - (lr / (1 - beta1^t)) m / (sqrt(v) / sqrt(1 - beta2^t) + eps)
// with PyTorch's defaults (lr 1e-3, betas 0.9 / 0.999, eps 1e-8) and eps added after the bias
// correction of sqrt(v), as PyTorch does (not the paper's sqrt(v_hat) + eps on v_hat; the two
// differ only in where eps sits). Bias corrections are computed in double. A step is three
// vectorized passes over the parameters and allocates nothing.
#ifndef GYMRPC_RL_NN_ADAM_H_
#define GYMRPC_RL_NN_ADAM_H_

#include <Eigen/Dense>
#include <cstdint>
#include <span>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "rl/nn/activation.h"
#include "rl/nn/mlp.h"

namespace gymrpc::nn {

struct AdamOptions {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

template <typename T>
class BasicAdam {
 public:
  // An optimizer for num_parameters parameters (the moments start at zero, step_count() at 0).
  // InvalidArgument unless learning_rate >= 0, 0 <= beta1, beta2 < 1, epsilon >= 0 (all finite)
  // and num_parameters >= 0.
  static absl::StatusOr<BasicAdam> Create(Eigen::Index num_parameters, const AdamOptions& options);
  // For the parameters of `net`.
  static absl::StatusOr<BasicAdam> Create(const BasicMlp<T>& net, const AdamOptions& options);

  // One update of net.Parameters() from net.Gradients() (which it leaves alone: ZeroGrad is the
  // caller's). InvalidArgument if the network's parameter count is not this optimizer's.
  absl::Status Step(BasicMlp<T>& net);
  // The same on any pair of spans of num_parameters() entries.
  absl::Status Step(std::span<T> parameters, std::span<const T> gradients);

  const AdamOptions& options() const { return options_; }
  // For schedules; InvalidArgument unless >= 0 and finite.
  absl::Status SetLearningRate(double learning_rate);
  // Steps taken since creation or Reset.
  int64_t step_count() const { return step_count_; }
  Eigen::Index num_parameters() const { return first_moment_.size(); }
  // Moments to zero, step count to 0.
  void Reset();

 private:
  BasicAdam(Eigen::Index num_parameters, const AdamOptions& options);

  AdamOptions options_;
  int64_t step_count_ = 0;
  Eigen::Array<T, Eigen::Dynamic, 1> first_moment_;
  Eigen::Array<T, Eigen::Dynamic, 1> second_moment_;
};

extern template class BasicAdam<float>;
extern template class BasicAdam<double>;

// The optimizer the agents use.
using Adam = BasicAdam<float>;

// Global gradient-norm clipping, as torch.nn.utils.clip_grad_norm_(parameters, max_norm): with
// norm the L2 norm of all the gradients together, scales them by max_norm / (norm + 1e-6) when
// that is below 1, and returns norm as it was before clipping. max_norm may be +infinity (only
// measure); InvalidArgument unless it is > 0. A NaN or infinite norm makes NaN gradients, as in
// PyTorch (error_if_nonfinite=False).
absl::StatusOr<float> ClipGradNorm(std::span<float> gradients, float max_norm);
absl::StatusOr<double> ClipGradNorm(std::span<double> gradients, double max_norm);
absl::StatusOr<float> ClipGradNorm(BasicMlp<float>& net, float max_norm);
absl::StatusOr<double> ClipGradNorm(BasicMlp<double>& net, double max_norm);

}  // namespace gymrpc::nn

#endif  // GYMRPC_RL_NN_ADAM_H_
