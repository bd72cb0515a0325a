#include "rl/nn/adam.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/nn/matrix_kernels.h"

namespace gymrpc::nn {
namespace {

absl::Status ValidateLearningRate(double learning_rate) {
  if (!(learning_rate >= 0.0) || !std::isfinite(learning_rate)) {
    return absl::InvalidArgumentError(
        absl::StrCat("Adam: learning_rate is ", learning_rate, "; allowed: a finite value >= 0"));
  }
  return absl::OkStatus();
}

absl::Status ValidateOptions(const AdamOptions& options) {
  RETURN_IF_ERROR(ValidateLearningRate(options.learning_rate));
  if (!(options.beta1 >= 0.0 && options.beta1 < 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("Adam: beta1 is ", options.beta1, "; allowed: 0 <= beta1 < 1"));
  }
  if (!(options.beta2 >= 0.0 && options.beta2 < 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("Adam: beta2 is ", options.beta2, "; allowed: 0 <= beta2 < 1"));
  }
  if (!(options.epsilon >= 0.0) || !std::isfinite(options.epsilon)) {
    return absl::InvalidArgumentError(
        absl::StrCat("Adam: epsilon is ", options.epsilon, "; allowed: a finite value >= 0"));
  }
  return absl::OkStatus();
}

template <typename T>
absl::StatusOr<T> ClipGradNormImpl(std::span<T> gradients, T max_norm) {
  if (!(max_norm > T{0})) {
    return absl::InvalidArgumentError(
        absl::StrCat("ClipGradNorm: max_norm is ", max_norm, "; allowed: > 0"));
  }
  Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>> grads(gradients.data(),
                                                       static_cast<Eigen::Index>(gradients.size()));
  const T norm = std::sqrt(grads.square().sum());
  const T scale = max_norm / (norm + T{1e-6});
  // Written so that a NaN scale (a NaN norm) also multiplies, as PyTorch's clamp does.
  if (!(scale >= T{1})) grads *= scale;
  return norm;
}

}  // namespace

template <typename T>
BasicAdam<T>::BasicAdam(Eigen::Index num_parameters, const AdamOptions& options)
    : options_(options),
      first_moment_(Eigen::Array<T, Eigen::Dynamic, 1>::Zero(num_parameters)),
      second_moment_(Eigen::Array<T, Eigen::Dynamic, 1>::Zero(num_parameters)) {}

template <typename T>
absl::StatusOr<BasicAdam<T>> BasicAdam<T>::Create(Eigen::Index num_parameters,
                                                  const AdamOptions& options) {
  RETURN_IF_ERROR(ValidateOptions(options));
  if (num_parameters < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("Adam: num_parameters is ", num_parameters, "; allowed: >= 0"));
  }
  return BasicAdam(num_parameters, options);
}

template <typename T>
absl::StatusOr<BasicAdam<T>> BasicAdam<T>::Create(const BasicMlp<T>& net,
                                                  const AdamOptions& options) {
  return Create(net.num_parameters(), options);
}

template <typename T>
absl::Status BasicAdam<T>::Step(BasicMlp<T>& net) {
  return Step(net.Parameters(), net.Gradients());
}

template <typename T>
absl::Status BasicAdam<T>::Step(std::span<T> parameters, std::span<const T> gradients) {
  const auto size = static_cast<size_t>(num_parameters());
  if (parameters.size() != size || gradients.size() != size) {
    return absl::InvalidArgumentError(
        absl::StrCat("Adam: ", parameters.size(), " parameters and ", gradients.size(),
                     " gradients; this optimizer was created for ", size));
  }
  ++step_count_;
  const double t = static_cast<double>(step_count_);
  const T beta1 = static_cast<T>(options_.beta1);
  const T beta2 = static_cast<T>(options_.beta2);
  const T step_size = static_cast<T>(options_.learning_rate / (1.0 - std::pow(options_.beta1, t)));
  const T inverse_bias_correction2_sqrt =
      static_cast<T>(1.0 / std::sqrt(1.0 - std::pow(options_.beta2, t)));
  const T epsilon = static_cast<T>(options_.epsilon);

  ApplyAdam(AdamUpdate<T>{.parameters = parameters.data(),
                          .gradients = gradients.data(),
                          .first_moment = first_moment_.data(),
                          .second_moment = second_moment_.data(),
                          .size = num_parameters(),
                          .beta1 = beta1,
                          .beta2 = beta2,
                          .step_size = step_size,
                          .inverse_bias_correction2_sqrt = inverse_bias_correction2_sqrt,
                          .epsilon = epsilon});
  return absl::OkStatus();
}

template <typename T>
absl::Status BasicAdam<T>::SetLearningRate(double learning_rate) {
  RETURN_IF_ERROR(ValidateLearningRate(learning_rate));
  options_.learning_rate = learning_rate;
  return absl::OkStatus();
}

template <typename T>
void BasicAdam<T>::Reset() {
  step_count_ = 0;
  first_moment_.setZero();
  second_moment_.setZero();
}

template class BasicAdam<float>;
template class BasicAdam<double>;

absl::StatusOr<float> ClipGradNorm(std::span<float> gradients, float max_norm) {
  return ClipGradNormImpl<float>(gradients, max_norm);
}

absl::StatusOr<double> ClipGradNorm(std::span<double> gradients, double max_norm) {
  return ClipGradNormImpl<double>(gradients, max_norm);
}

absl::StatusOr<float> ClipGradNorm(BasicMlp<float>& net, float max_norm) {
  return ClipGradNormImpl<float>(net.Gradients(), max_norm);
}

absl::StatusOr<double> ClipGradNorm(BasicMlp<double>& net, double max_norm) {
  return ClipGradNormImpl<double>(net.Gradients(), max_norm);
}

}  // namespace gymrpc::nn
