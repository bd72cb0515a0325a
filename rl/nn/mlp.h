// BasicMlp: a multilayer perceptron (dense layers) with a hand-written backward pass, the network
// of the neural agents (DQN, DDPG, TD3, SAC). Mlp is the float network the agents train;
// BasicMlp<double> is the same code in double, for gradient checks.
//
// Shape. Layer sizes (input, hidden..., output), e.g. 4-64-64-2; every hidden layer uses the
// hidden activation, the last layer the output activation. Layer l maps
//   a[l+1] = f(W[l] a[l] + b[l]),   W[l]: size[l+1] x size[l],   b[l]: size[l+1],
// on a batch held one sample per column (see activation.h): input is input_size x batch, output
// is output_size x batch.
//
// Parameters. All weights and biases live in one contiguous vector, layer by layer, each layer
// its W in column-major order (Eigen's; the transpose of PyTorch's row-major (out, in) weight
// memory) followed by its b. Gradients mirror it in a second vector. Weights(l) / Biases(l)
// are views into those vectors, Parameters() / Gradients() the whole vectors as spans, so Adam,
// gradient clipping, target updates and saving are each one pass over one array.
//
// Initialisation is PyTorch's default for nn.Linear, which is what Stable-Baselines3's DQN, DDPG
// and TD3 networks use: W and b ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)) for every layer (PyTorch
// writes it as kaiming_uniform_(a=sqrt(5)) for W). It is one rule for ReLU and tanh alike and the
// one published RL baselines were tuned with. MlpConfig::output_init_bound optionally draws the
// output layer from a narrower U(-b, b) instead, as the DDPG paper does with b = 3e-3 so that
// the initial actions and Q-values are near zero. Draws come from gymrpc::Rng(seed) in a fixed
// order: layer by layer, W row by row (PyTorch's memory order) then b; each draw is made in
// double and rounded to the scalar type, so a float and a double network of one seed hold the
// same numbers up to that rounding, and one seed gives the same network on every machine (as
// long as Rng::Uniform(low, high) is not compiled into an FMA: see rng.h).
//
// Workspace. Forward keeps every layer's activations and Backward writes every layer's gradient
// into buffers the network owns, sized for the largest batch seen so far (or Reserve'd), and
// reused for any smaller batch: after the first step at the largest batch, Forward, Backward
// and the target updates allocate nothing, for any layer width (large products are tiled so
// that Eigen packs them on the stack; see matrix_product_kernel.cc). Views returned by Forward /
// Backward point into those buffers: they are valid until the next non-const call. The products
// run on the calling thread (Eigen without OpenMP), on the kernels matrix_kernels.h picks for
// the CPU at run time (AVX2 and FMA where it has them).
//
// Saving and loading: mlp_file.h, the network file format.
//
// Not thread-safe: Forward and Backward write the workspace. Copyable (a copy is independent)
// and movable.
#ifndef GYMRPC_RL_NN_MLP_H_
#define GYMRPC_RL_NN_MLP_H_

#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "rl/nn/activation.h"

namespace gymrpc::nn {

// The limits of a network's shape, which Create and the file format (mlp_file.h) check.
inline constexpr int kMaxLayerSize = 1 << 20;
inline constexpr int kMaxLayerSizes = 64;  // input + up to 62 hidden + output
inline constexpr uint64_t kMaxParameters = uint64_t{1} << 28;

// The number of parameters of a network of these layer sizes (input, hidden..., output): the
// sum over layers of size[l+1] * (size[l] + 1).
uint64_t CountParameters(const std::vector<int>& layer_sizes);
// "4-64-64-2": for messages.
std::string LayerSizesString(const std::vector<int>& layer_sizes);

struct MlpConfig {
  int input_size = 0;
  // Any number of hidden layers, including none (a linear or logistic-like model).
  std::vector<int> hidden_sizes;
  int output_size = 0;
  Activation hidden_activation = Activation::kRelu;
  Activation output_activation = Activation::kIdentity;
  // If > 0, the output layer's W and b are drawn from U(-b, b) instead of PyTorch's default
  // (the DDPG paper's final layers use 3e-3). Only affects initialisation; not saved.
  double output_init_bound = 0.0;
};

template <typename T>
class BasicMlp {
 public:
  using Scalar = T;
  using Matrix = MatrixX<T>;
  using Vector = VectorX<T>;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;
  using VectorMap = Eigen::Map<Vector>;
  using ConstVectorMap = Eigen::Map<const Vector>;

  // A network initialised as the header comment says. InvalidArgument if a size is not in
  // 1 .. 2^20, there are more than 62 hidden layers, the network would have more than 2^28
  // parameters, an activation is not an enumerator, or output_init_bound is negative or not
  // finite.
  static absl::StatusOr<BasicMlp> Create(const MlpConfig& config, uint64_t seed);

  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }
  // Dense layers, hidden layers + 1.
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
  // input, hidden..., output.
  const std::vector<int>& layer_sizes() const { return sizes_; }
  Activation hidden_activation() const { return hidden_activation_; }
  Activation output_activation() const { return output_activation_; }
  Eigen::Index num_parameters() const { return params_.size(); }
  // Same layer sizes and activations (what CopyFrom, SoftUpdateFrom and loading require).
  bool SameShape(const BasicMlp& other) const;
  // "4-64-64-2 relu/identity": for messages.
  std::string ShapeString() const;

  // Sizes the workspace for batches of up to batch_size columns (Forward grows it on demand,
  // so this only moves the allocation to a convenient time).
  void Reserve(Eigen::Index batch_size);

  // The output (output_size x batch) for input (input_size x batch, any batch >= 0 columns).
  // Keeps the activations for the next Backward. InvalidArgument on a wrong number of rows.
  // Here and in Backward, a matrix, a Map or a block binds without a copy; an expression
  // (2 * x, -g) is first evaluated into a temporary, which allocates.
  absl::StatusOr<ConstMatrixMap> Forward(const Eigen::Ref<const Matrix>& input);

  // Backpropagates grad_output = dLoss/dOutput (output_size x batch, the batch of the last
  // Forward) through the activations the last Forward kept: adds dLoss/dParameters to
  // Gradients() (accumulating, as PyTorch's backward: call ZeroGrad() between steps) and returns
  // dLoss/dInput (input_size x batch). FailedPrecondition before any Forward; InvalidArgument
  // on a wrong shape.
  absl::StatusOr<ConstMatrixMap> Backward(const Eigen::Ref<const Matrix>& grad_output);

  // As Backward, but leaves Gradients() alone and skips the weight-gradient products: only
  // dLoss/dInput, e.g. dQ/dAction of a DDPG critic for its actor's update.
  absl::StatusOr<ConstMatrixMap> InputGradient(const Eigen::Ref<const Matrix>& grad_output);

  // Gradients() <- 0.
  void ZeroGrad();

  std::span<T> Parameters() { return {params_.data(), static_cast<size_t>(params_.size())}; }
  std::span<const T> Parameters() const {
    return {params_.data(), static_cast<size_t>(params_.size())};
  }
  std::span<T> Gradients() { return {grads_.data(), static_cast<size_t>(grads_.size())}; }
  std::span<const T> Gradients() const {
    return {grads_.data(), static_cast<size_t>(grads_.size())};
  }

  // Views of layer l's parameters and gradients (0 <= l < num_layers()), into the vectors above:
  // W[l] is size[l+1] x size[l], b[l] has size[l+1] entries.
  MatrixMap Weights(int layer);
  ConstMatrixMap Weights(int layer) const;
  VectorMap Biases(int layer);
  ConstVectorMap Biases(int layer) const;
  MatrixMap WeightGradients(int layer);
  ConstMatrixMap WeightGradients(int layer) const;
  VectorMap BiasGradients(int layer);
  ConstVectorMap BiasGradients(int layer) const;

  // Hard target update: parameters <- source's. InvalidArgument unless SameShape(source).
  absl::Status CopyFrom(const BasicMlp& source);

  // Soft (Polyak) target update: parameters <- tau * source + (1 - tau) * parameters.
  // InvalidArgument unless SameShape(source) and 0 <= tau <= 1.
  absl::Status SoftUpdateFrom(const BasicMlp& source, T tau);

 private:
  // Offsets of a layer's W and b in the parameter (and gradient) vector.
  struct LayerOffsets {
    Eigen::Index weights;
    Eigen::Index biases;
  };

  BasicMlp(std::vector<int> sizes, Activation hidden_activation, Activation output_activation);

  Activation LayerActivation(int layer) const {
    return layer + 1 == num_layers() ? output_activation_ : hidden_activation_;
  }
  // The batch columns of workspace buffer `buffers[index]`, which has sizes_[index] rows.
  MatrixMap Columns(std::vector<Matrix>& buffers, int index, Eigen::Index batch);
  absl::StatusOr<ConstMatrixMap> BackwardImpl(const Eigen::Ref<const Matrix>& grad_output,
                                              bool accumulate_parameter_gradients);

  std::vector<int> sizes_;
  Activation hidden_activation_;
  Activation output_activation_;
  std::vector<LayerOffsets> offsets_;
  Vector params_;
  Vector grads_;

  // Workspace, capacity_ columns each: activations_[i] holds a[i] (activations_[0] a copy of the
  // input), deltas_[i] holds dLoss/da[i] and then dLoss/dz of the layer producing a[i]
  // (deltas_[0] is dLoss/dInput).
  Eigen::Index capacity_ = 0;
  Eigen::Index batch_ = -1;  // columns of the last Forward; -1 before the first.
  std::vector<Matrix> activations_;
  std::vector<Matrix> deltas_;
};

extern template class BasicMlp<float>;
extern template class BasicMlp<double>;

// The network the agents use.
using Mlp = BasicMlp<float>;

}  // namespace gymrpc::nn

#endif  // GYMRPC_RL_NN_MLP_H_
