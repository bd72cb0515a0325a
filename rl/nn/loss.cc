#include "rl/nn/loss.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace gymrpc::nn {
namespace {

template <typename T>
absl::Status CheckShapes(const char* loss, const Eigen::Ref<const MatrixX<T>>& prediction,
                         const Eigen::Ref<const MatrixX<T>>& target,
                         const Eigen::Ref<MatrixX<T>>& grad) {
  if (prediction.size() == 0) {
    return absl::InvalidArgumentError(absl::StrCat(loss, ": the prediction is empty"));
  }
  if (target.rows() != prediction.rows() || target.cols() != prediction.cols() ||
      grad.rows() != prediction.rows() || grad.cols() != prediction.cols()) {
    return absl::InvalidArgumentError(
        absl::StrCat(loss, ": prediction ", prediction.rows(), " x ", prediction.cols(),
                     ", target ", target.rows(), " x ", target.cols(), ", grad ", grad.rows(),
                     " x ", grad.cols(), "; all three must have one shape"));
  }
  return absl::OkStatus();
}

template <typename T>
absl::StatusOr<T> Mse(const Eigen::Ref<const MatrixX<T>>& prediction,
                      const Eigen::Ref<const MatrixX<T>>& target, Eigen::Ref<MatrixX<T>> grad) {
  if (absl::Status status = CheckShapes<T>("MseLoss", prediction, target, grad); !status.ok()) {
    return status;
  }
  const T count = static_cast<T>(prediction.size());
  grad = prediction - target;
  const T loss = grad.squaredNorm() / count;
  grad *= T{2} / count;
  return loss;
}

template <typename T>
absl::StatusOr<T> Huber(const Eigen::Ref<const MatrixX<T>>& prediction,
                        const Eigen::Ref<const MatrixX<T>>& target, Eigen::Ref<MatrixX<T>> grad,
                        T delta) {
  if (!(delta > T{0}) || !std::isfinite(delta)) {
    return absl::InvalidArgumentError(
        absl::StrCat("HuberLoss: delta is ", delta, "; allowed: a finite value > 0"));
  }
  if (absl::Status status = CheckShapes<T>("HuberLoss", prediction, target, grad); !status.ok()) {
    return status;
  }
  const T count = static_cast<T>(prediction.size());
  grad = prediction - target;
  const auto abs_diff = grad.array().abs();
  const T loss = (abs_diff <= delta)
                     .select(T{0.5} * grad.array().square(), delta * (abs_diff - T{0.5} * delta))
                     .sum() /
                 count;
  grad = grad.cwiseMax(-delta).cwiseMin(delta) / count;
  return loss;
}

}  // namespace

absl::StatusOr<float> MseLoss(const Eigen::Ref<const MatrixX<float>>& prediction,
                              const Eigen::Ref<const MatrixX<float>>& target,
                              Eigen::Ref<MatrixX<float>> grad) {
  return Mse<float>(prediction, target, grad);
}

absl::StatusOr<double> MseLoss(const Eigen::Ref<const MatrixX<double>>& prediction,
                               const Eigen::Ref<const MatrixX<double>>& target,
                               Eigen::Ref<MatrixX<double>> grad) {
  return Mse<double>(prediction, target, grad);
}

absl::StatusOr<float> HuberLoss(const Eigen::Ref<const MatrixX<float>>& prediction,
                                const Eigen::Ref<const MatrixX<float>>& target,
                                Eigen::Ref<MatrixX<float>> grad, float delta) {
  return Huber<float>(prediction, target, grad, delta);
}

absl::StatusOr<double> HuberLoss(const Eigen::Ref<const MatrixX<double>>& prediction,
                                 const Eigen::Ref<const MatrixX<double>>& target,
                                 Eigen::Ref<MatrixX<double>> grad, double delta) {
  return Huber<double>(prediction, target, grad, delta);
}

}  // namespace gymrpc::nn
