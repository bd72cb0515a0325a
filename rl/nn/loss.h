// Regression losses of the nn module: mean squared error and Huber, each returning the loss and
// writing its gradient with respect to the predictions, ready for BasicMlp::Backward.
//
// Both reduce by the mean over all entries, as PyTorch's reduction="mean": for the usual
// prediction of one row per sample (a DQN's Q(s, a), a critic's Q(s, a)) that is the mean over
// the batch. The gradient is that of the mean, so it carries the 1/N.
#ifndef GYMRPC_RL_NN_LOSS_H_
#define GYMRPC_RL_NN_LOSS_H_

#include <Eigen/Dense>

#include "absl/status/statusor.h"
#include "rl/nn/activation.h"

namespace gymrpc::nn {

// Each function comes in float and double (overloads, so the scalar type is picked from the
// arguments: a Map, a block or a matrix all bind without a copy).

// mean((prediction - target)^2), as torch.nn.functional.mse_loss; grad <- 2 (prediction -
// target) / N. prediction, target and grad have one shape with N > 0 entries, else
// InvalidArgument. grad may share storage with prediction or target.
absl::StatusOr<float> MseLoss(const Eigen::Ref<const MatrixX<float>>& prediction,
                              const Eigen::Ref<const MatrixX<float>>& target,
                              Eigen::Ref<MatrixX<float>> grad);
absl::StatusOr<double> MseLoss(const Eigen::Ref<const MatrixX<double>>& prediction,
                               const Eigen::Ref<const MatrixX<double>>& target,
                               Eigen::Ref<MatrixX<double>> grad);

// Huber loss, mean over entries of 0.5 d^2 where |d| <= delta and delta (|d| - delta / 2)
// elsewhere, d = prediction - target; grad <- clamp(d, -delta, delta) / N. With delta = 1 this
// is torch.nn.functional.smooth_l1_loss (beta = 1) and huber_loss (delta = 1), the loss of
// Stable-Baselines3's DQN. Shapes as MseLoss; InvalidArgument unless delta > 0 and finite.
absl::StatusOr<float> HuberLoss(const Eigen::Ref<const MatrixX<float>>& prediction,
                                const Eigen::Ref<const MatrixX<float>>& target,
                                Eigen::Ref<MatrixX<float>> grad, float delta = 1.0f);
absl::StatusOr<double> HuberLoss(const Eigen::Ref<const MatrixX<double>>& prediction,
                                 const Eigen::Ref<const MatrixX<double>>& target,
                                 Eigen::Ref<MatrixX<double>> grad, double delta = 1.0);

}  // namespace gymrpc::nn

#endif  // GYMRPC_RL_NN_LOSS_H_
