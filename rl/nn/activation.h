// Activations of the nn module: ReLU, tanh and identity, forward and derivative on matrices.
//
// This header also names the matrix types the whole module uses. Every function and class of
// gymrpc::nn is a template on the scalar type, instantiated (in the .cc files) for float and
// double only: float is what the agents train with (twice the SIMD lanes of double, half the
// memory traffic, and the precision RL needs), double is what the tests check gradients with,
// since a central finite difference in float cannot resolve a relative error below ~1e-3.
//
// Layout: matrices are Eigen's default column-major, and a batch holds one sample per column
// (features x batch). A sample is then contiguous in memory, the first n columns of a buffer are
// a contiguous batch of n, and a layer is one GEMM, W (out x in) * X (in x batch).
#ifndef GYMRPC_RL_NN_ACTIVATION_H_
#define GYMRPC_RL_NN_ACTIVATION_H_

#include <Eigen/Dense>
#include <cstdint>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace gymrpc::nn {

template <typename T>
using MatrixX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// The values are stored in saved network files: never renumber them.
enum class Activation : uint32_t {
  kIdentity = 0,  // f(z) = z, the linear output of a regression head (Q-values, a critic).
  kRelu = 1,      // f(z) = max(z, 0); f'(0) = 0, as PyTorch.
  kTanh = 2,      // f(z) = tanh(z); a bounded output (a DDPG actor's action in [-1, 1]).
};

// "identity", "relu" or "tanh".
absl::string_view ActivationName(Activation activation);

// The inverse of ActivationName (also accepts "linear" for kIdentity); InvalidArgument naming the
// allowed names otherwise.
absl::StatusOr<Activation> ActivationFromName(absl::string_view name);

// True for the three enumerators (a value read from a file may be anything).
bool IsValidActivation(uint32_t value);

// Each function comes in float and double (overloads, so the scalar type is picked from the
// arguments: a Map, a block or a matrix all bind without a copy).

// x <- f(x), elementwise, in place.
void ActivateInPlace(Activation activation, Eigen::Ref<MatrixX<float>> x);
void ActivateInPlace(Activation activation, Eigen::Ref<MatrixX<double>> x);

// The derivative is taken from the activation's output y = f(z), not from z: for all three,
// f'(z) is a function of y (identity: 1, ReLU: [y > 0], tanh: 1 - y^2), so a network keeps only
// its activations for the backward pass.
//
// derivative <- f'(z) where y = f(z); y and derivative have the same shape.
void DerivativeFromOutput(Activation activation, const Eigen::Ref<const MatrixX<float>>& y,
                          Eigen::Ref<MatrixX<float>> derivative);
void DerivativeFromOutput(Activation activation, const Eigen::Ref<const MatrixX<double>>& y,
                          Eigen::Ref<MatrixX<double>> derivative);

// grad <- grad .* f'(z) where y = f(z): turns dLoss/dy into dLoss/dz in place, the step of a
// backward pass through an activation. Same shapes.
void MultiplyByDerivative(Activation activation, const Eigen::Ref<const MatrixX<float>>& y,
                          Eigen::Ref<MatrixX<float>> grad);
void MultiplyByDerivative(Activation activation, const Eigen::Ref<const MatrixX<double>>& y,
                          Eigen::Ref<MatrixX<double>> grad);

}  // namespace gymrpc::nn

#endif  // GYMRPC_RL_NN_ACTIVATION_H_
