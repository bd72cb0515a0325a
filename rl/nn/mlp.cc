#include "rl/nn/mlp.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/rng.h"
#include "common/status_macros.h"
#include "rl/nn/matrix_kernels.h"

namespace gymrpc::nn {

std::string LayerSizesString(const std::vector<int>& layer_sizes) {
  return absl::StrJoin(layer_sizes, "-");
}

uint64_t CountParameters(const std::vector<int>& layer_sizes) {
  uint64_t count = 0;
  for (size_t i = 0; i + 1 < layer_sizes.size(); ++i) {
    count +=
        static_cast<uint64_t>(layer_sizes[i + 1]) * (static_cast<uint64_t>(layer_sizes[i]) + 1);
  }
  return count;
}

namespace {

absl::Status ValidateSizes(const std::vector<int>& sizes) {
  if (sizes.size() < 2 || sizes.size() > static_cast<size_t>(kMaxLayerSizes)) {
    return absl::InvalidArgumentError(absl::StrCat("a network has 2 to ", kMaxLayerSizes,
                                                   " layer sizes (input, hidden..., output), not ",
                                                   sizes.size()));
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] < 1 || sizes[i] > kMaxLayerSize) {
      const std::string what = i == 0                  ? "input size"
                               : i + 1 == sizes.size() ? "output size"
                                                       : absl::StrCat("hidden size ", i - 1);
      return absl::InvalidArgumentError(
          absl::StrCat(what, " is ", sizes[i], "; allowed: 1 to ", kMaxLayerSize));
    }
  }
  if (const uint64_t count = CountParameters(sizes); count > kMaxParameters) {
    return absl::InvalidArgumentError(
        absl::StrCat("layer sizes ", LayerSizesString(sizes), " make ", count,
                     " parameters, more than the limit ", kMaxParameters));
  }
  return absl::OkStatus();
}

// An operand or destination of a product on the kernels of matrix_kernels.h, from a Map.
template <typename Map>
StridedMatrix<const typename Map::Scalar> Operand(const Map& m) {
  return {m.data(), m.rows(), m.cols(), m.outerStride()};
}
template <typename T>
StridedMatrix<T> Destination(Eigen::Map<MatrixX<T>> m) {
  return {m.data(), m.rows(), m.cols(), m.outerStride()};
}

}  // namespace

template <typename T>
BasicMlp<T>::BasicMlp(std::vector<int> sizes, Activation hidden_activation,
                      Activation output_activation)
    : sizes_(std::move(sizes)),
      hidden_activation_(hidden_activation),
      output_activation_(output_activation) {
  Eigen::Index offset = 0;
  for (size_t i = 0; i + 1 < sizes_.size(); ++i) {
    const Eigen::Index weights = offset;
    offset += Eigen::Index{sizes_[i + 1]} * sizes_[i];
    offsets_.push_back({weights, offset});
    offset += sizes_[i + 1];
  }
  params_ = Vector::Zero(offset);
  grads_ = Vector::Zero(offset);
  activations_.resize(sizes_.size());
  deltas_.resize(sizes_.size());
}

template <typename T>
absl::StatusOr<BasicMlp<T>> BasicMlp<T>::Create(const MlpConfig& config, uint64_t seed) {
  std::vector<int> sizes = {config.input_size};
  sizes.insert(sizes.end(), config.hidden_sizes.begin(), config.hidden_sizes.end());
  sizes.push_back(config.output_size);
  RETURN_IF_ERROR(ValidateSizes(sizes));
  for (const Activation activation : {config.hidden_activation, config.output_activation}) {
    if (!IsValidActivation(static_cast<uint32_t>(activation))) {
      return absl::InvalidArgumentError(
          absl::StrCat("activation value ", static_cast<uint32_t>(activation),
                       " is not one of identity (0), relu (1), tanh (2)"));
    }
  }
  if (!(config.output_init_bound >= 0.0) || !std::isfinite(config.output_init_bound)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "output_init_bound is ", config.output_init_bound, "; allowed: a finite value >= 0"));
  }
  BasicMlp net(std::move(sizes), config.hidden_activation, config.output_activation);
  Rng rng(seed);
  for (int layer = 0; layer < net.num_layers(); ++layer) {
    const bool narrow = layer + 1 == net.num_layers() && config.output_init_bound > 0.0;
    const double bound = narrow ? config.output_init_bound : 1.0 / std::sqrt(net.sizes_[layer]);
    MatrixMap weights = net.Weights(layer);
    for (Eigen::Index row = 0; row < weights.rows(); ++row) {
      for (Eigen::Index col = 0; col < weights.cols(); ++col) {
        weights(row, col) = static_cast<T>(rng.Uniform(-bound, bound));
      }
    }
    VectorMap biases = net.Biases(layer);
    for (Eigen::Index row = 0; row < biases.size(); ++row) {
      biases(row) = static_cast<T>(rng.Uniform(-bound, bound));
    }
  }
  return net;
}

template <typename T>
bool BasicMlp<T>::SameShape(const BasicMlp& other) const {
  return sizes_ == other.sizes_ && hidden_activation_ == other.hidden_activation_ &&
         output_activation_ == other.output_activation_;
}

template <typename T>
std::string BasicMlp<T>::ShapeString() const {
  return absl::StrCat(LayerSizesString(sizes_), " ", ActivationName(hidden_activation_), "/",
                      ActivationName(output_activation_));
}

template <typename T>
void BasicMlp<T>::Reserve(Eigen::Index batch_size) {
  if (batch_size <= capacity_) return;
  capacity_ = batch_size;
  for (size_t i = 0; i < sizes_.size(); ++i) {
    activations_[i].resize(sizes_[i], capacity_);
    deltas_[i].resize(sizes_[i], capacity_);
  }
}

template <typename T>
typename BasicMlp<T>::MatrixMap BasicMlp<T>::Columns(std::vector<Matrix>& buffers, int index,
                                                     Eigen::Index batch) {
  return MatrixMap(buffers[index].data(), sizes_[index], batch);
}

template <typename T>
absl::StatusOr<typename BasicMlp<T>::ConstMatrixMap> BasicMlp<T>::Forward(
    const Eigen::Ref<const Matrix>& input) {
  if (input.rows() != input_size()) {
    return absl::InvalidArgumentError(absl::StrCat("Forward: the input has ", input.rows(),
                                                   " rows; the network (", ShapeString(),
                                                   ") takes ", input_size()));
  }
  const Eigen::Index batch = input.cols();
  Reserve(batch);
  Columns(activations_, 0, batch) = input;
  for (int layer = 0; layer < num_layers(); ++layer) {
    MatrixMap z = Columns(activations_, layer + 1, batch);
    Multiply(Product<T>{.lhs = Operand(Weights(layer)),
                        .rhs = Operand(Columns(activations_, layer, batch)),
                        .dst = Destination<T>(z)});
    z.colwise() += Biases(layer);
    ActivateInPlace(LayerActivation(layer), z);
  }
  batch_ = batch;
  return ConstMatrixMap(activations_.back().data(), output_size(), batch);
}

template <typename T>
absl::StatusOr<typename BasicMlp<T>::ConstMatrixMap> BasicMlp<T>::Backward(
    const Eigen::Ref<const Matrix>& grad_output) {
  return BackwardImpl(grad_output, /*accumulate_parameter_gradients=*/true);
}

template <typename T>
absl::StatusOr<typename BasicMlp<T>::ConstMatrixMap> BasicMlp<T>::InputGradient(
    const Eigen::Ref<const Matrix>& grad_output) {
  return BackwardImpl(grad_output, /*accumulate_parameter_gradients=*/false);
}

template <typename T>
absl::StatusOr<typename BasicMlp<T>::ConstMatrixMap> BasicMlp<T>::BackwardImpl(
    const Eigen::Ref<const Matrix>& grad_output, bool accumulate_parameter_gradients) {
  if (batch_ < 0) {
    return absl::FailedPreconditionError("Backward before any Forward");
  }
  if (grad_output.rows() != output_size() || grad_output.cols() != batch_) {
    return absl::InvalidArgumentError(
        absl::StrCat("Backward: the output gradient is ", grad_output.rows(), " x ",
                     grad_output.cols(), "; the last Forward's output was ", output_size(), " x ",
                     batch_, " (", ShapeString(), ")"));
  }
  const Eigen::Index batch = batch_;
  const int last = num_layers();
  MatrixMap delta = Columns(deltas_, last, batch);
  delta = grad_output;
  MultiplyByDerivative(output_activation_, Columns(activations_, last, batch), delta);
  for (int layer = last - 1; layer >= 0; --layer) {
    const MatrixMap layer_delta = Columns(deltas_, layer + 1, batch);
    const MatrixMap layer_input = Columns(activations_, layer, batch);
    if (accumulate_parameter_gradients) {
      Multiply(Product<T>{.lhs = Operand(layer_delta),
                          .rhs = Operand(layer_input),
                          .transpose_rhs = true,
                          .dst = Destination<T>(WeightGradients(layer)),
                          .accumulate = true});
      BiasGradients(layer) += layer_delta.rowwise().sum();
    }
    MatrixMap input_delta = Columns(deltas_, layer, batch);
    Multiply(Product<T>{.lhs = Operand(Weights(layer)),
                        .transpose_lhs = true,
                        .rhs = Operand(layer_delta),
                        .dst = Destination<T>(input_delta)});
    if (layer > 0) MultiplyByDerivative(hidden_activation_, layer_input, input_delta);
  }
  return ConstMatrixMap(deltas_.front().data(), input_size(), batch);
}

template <typename T>
void BasicMlp<T>::ZeroGrad() {
  grads_.setZero();
}

template <typename T>
typename BasicMlp<T>::MatrixMap BasicMlp<T>::Weights(int layer) {
  return MatrixMap(params_.data() + offsets_[layer].weights, sizes_[layer + 1], sizes_[layer]);
}

template <typename T>
typename BasicMlp<T>::ConstMatrixMap BasicMlp<T>::Weights(int layer) const {
  return ConstMatrixMap(params_.data() + offsets_[layer].weights, sizes_[layer + 1], sizes_[layer]);
}

template <typename T>
typename BasicMlp<T>::VectorMap BasicMlp<T>::Biases(int layer) {
  return VectorMap(params_.data() + offsets_[layer].biases, sizes_[layer + 1]);
}

template <typename T>
typename BasicMlp<T>::ConstVectorMap BasicMlp<T>::Biases(int layer) const {
  return ConstVectorMap(params_.data() + offsets_[layer].biases, sizes_[layer + 1]);
}

template <typename T>
typename BasicMlp<T>::MatrixMap BasicMlp<T>::WeightGradients(int layer) {
  return MatrixMap(grads_.data() + offsets_[layer].weights, sizes_[layer + 1], sizes_[layer]);
}

template <typename T>
typename BasicMlp<T>::ConstMatrixMap BasicMlp<T>::WeightGradients(int layer) const {
  return ConstMatrixMap(grads_.data() + offsets_[layer].weights, sizes_[layer + 1], sizes_[layer]);
}

template <typename T>
typename BasicMlp<T>::VectorMap BasicMlp<T>::BiasGradients(int layer) {
  return VectorMap(grads_.data() + offsets_[layer].biases, sizes_[layer + 1]);
}

template <typename T>
typename BasicMlp<T>::ConstVectorMap BasicMlp<T>::BiasGradients(int layer) const {
  return ConstVectorMap(grads_.data() + offsets_[layer].biases, sizes_[layer + 1]);
}

template <typename T>
absl::Status BasicMlp<T>::CopyFrom(const BasicMlp& source) {
  if (!SameShape(source)) {
    return absl::InvalidArgumentError(absl::StrCat("CopyFrom: the source is ", source.ShapeString(),
                                                   ", this network is ", ShapeString()));
  }
  params_ = source.params_;
  return absl::OkStatus();
}

template <typename T>
absl::Status BasicMlp<T>::SoftUpdateFrom(const BasicMlp& source, T tau) {
  if (!SameShape(source)) {
    return absl::InvalidArgumentError(absl::StrCat("SoftUpdateFrom: the source is ",
                                                   source.ShapeString(), ", this network is ",
                                                   ShapeString()));
  }
  if (!(tau >= T{0} && tau <= T{1})) {
    return absl::InvalidArgumentError(
        absl::StrCat("SoftUpdateFrom: tau is ", tau, "; allowed: 0 to 1"));
  }
  params_ = tau * source.params_ + (T{1} - tau) * params_;
  return absl::OkStatus();
}

template class BasicMlp<float>;
template class BasicMlp<double>;

}  // namespace gymrpc::nn
