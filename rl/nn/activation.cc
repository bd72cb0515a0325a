#include "rl/nn/activation.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace gymrpc::nn {

absl::string_view ActivationName(Activation activation) {
  switch (activation) {
    case Activation::kIdentity:
      return "identity";
    case Activation::kRelu:
      return "relu";
    case Activation::kTanh:
      return "tanh";
  }
  return "unknown";
}

absl::StatusOr<Activation> ActivationFromName(absl::string_view name) {
  if (name == "identity" || name == "linear") return Activation::kIdentity;
  if (name == "relu") return Activation::kRelu;
  if (name == "tanh") return Activation::kTanh;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown activation \"", name, "\"; allowed: identity (or linear), relu, tanh"));
}

bool IsValidActivation(uint32_t value) {
  return value == static_cast<uint32_t>(Activation::kIdentity) ||
         value == static_cast<uint32_t>(Activation::kRelu) ||
         value == static_cast<uint32_t>(Activation::kTanh);
}

namespace {

template <typename T>
void Activate(Activation activation, Eigen::Ref<MatrixX<T>> x) {
  switch (activation) {
    case Activation::kIdentity:
      return;
    case Activation::kRelu:
      x = x.cwiseMax(T{0});
      return;
    case Activation::kTanh:
      x = x.array().tanh().matrix();
      return;
  }
}

template <typename T>
void Derivative(Activation activation, const Eigen::Ref<const MatrixX<T>>& y,
                Eigen::Ref<MatrixX<T>> derivative) {
  switch (activation) {
    case Activation::kIdentity:
      derivative.setOnes();
      return;
    case Activation::kRelu:
      derivative = (y.array() > T{0}).template cast<T>().matrix();
      return;
    case Activation::kTanh:
      derivative = (T{1} - y.array().square()).matrix();
      return;
  }
}

template <typename T>
void MultiplyDerivative(Activation activation, const Eigen::Ref<const MatrixX<T>>& y,
                        Eigen::Ref<MatrixX<T>> grad) {
  switch (activation) {
    case Activation::kIdentity:
      return;
    case Activation::kRelu:
      // A loop the compiler turns into a branch-free blend: Eigen's select on these strided
      // blocks ran a branch per element, mispredicted half the time on ReLU's random masks
      // (16% of a DDPG training's time).
      for (Eigen::Index j = 0; j < grad.cols(); ++j) {
        T* g = grad.col(j).data();
        const T* out = y.col(j).data();
        for (Eigen::Index i = 0; i < grad.rows(); ++i) g[i] = out[i] > T{0} ? g[i] : T{0};
      }
      return;
    case Activation::kTanh:
      grad.array() *= T{1} - y.array().square();
      return;
  }
}

}  // namespace

void ActivateInPlace(Activation activation, Eigen::Ref<MatrixX<float>> x) {
  Activate<float>(activation, x);
}
void ActivateInPlace(Activation activation, Eigen::Ref<MatrixX<double>> x) {
  Activate<double>(activation, x);
}

void DerivativeFromOutput(Activation activation, const Eigen::Ref<const MatrixX<float>>& y,
                          Eigen::Ref<MatrixX<float>> derivative) {
  Derivative<float>(activation, y, derivative);
}
void DerivativeFromOutput(Activation activation, const Eigen::Ref<const MatrixX<double>>& y,
                          Eigen::Ref<MatrixX<double>> derivative) {
  Derivative<double>(activation, y, derivative);
}

void MultiplyByDerivative(Activation activation, const Eigen::Ref<const MatrixX<float>>& y,
                          Eigen::Ref<MatrixX<float>> grad) {
  MultiplyDerivative<float>(activation, y, grad);
}
void MultiplyByDerivative(Activation activation, const Eigen::Ref<const MatrixX<double>>& y,
                          Eigen::Ref<MatrixX<double>> grad) {
  MultiplyDerivative<double>(activation, y, grad);
}

}  // namespace gymrpc::nn
