// BasicMlp: construction, seeded initialisation, parameter layout, forward on hand-computed
// cases, the workspace, gradient accumulation, target updates, and save / load (mlp_file.h). The
// backward pass itself is checked against finite differences in nn_test.cc.
#include "rl/nn/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "common/rng.h"
#include "gmock/gmock.h"
#include "rl/nn/activation.h"
#include "rl/nn/mlp_file.h"
#include "tests/scratch_dir.h"

namespace gymrpc::nn {
namespace {

using ::testing::HasSubstr;
using MlpD = BasicMlp<double>;

MlpConfig Config(int input_size, std::vector<int> hidden_sizes, int output_size,
                 Activation hidden = Activation::kRelu, Activation output = Activation::kIdentity) {
  MlpConfig config;
  config.input_size = input_size;
  config.hidden_sizes = std::move(hidden_sizes);
  config.output_size = output_size;
  config.hidden_activation = hidden;
  config.output_activation = output;
  return config;
}

template <typename T>
MatrixX<T> RandomMatrix(Eigen::Index rows, Eigen::Index cols, uint64_t seed) {
  Rng rng(seed);
  MatrixX<T> m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = static_cast<T>(rng.Uniform(-1.0, 1.0));
  }
  return m;
}

// Same length and the same bits (so -0.0 != 0.0 and NaN == NaN), for two spans.
template <typename A, typename B>
bool BitEqual(const A& a, const B& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

std::string TempPath(const std::string& name) {
  static const testing::ScratchDir dir("gymrpc_mlp_test");  // Removed at exit.
  return dir.Path(name);
}

TEST(ActivationTest, NamesRoundTrip) {
  for (const Activation a : {Activation::kIdentity, Activation::kRelu, Activation::kTanh}) {
    EXPECT_EQ(*ActivationFromName(ActivationName(a)), a);
  }
  EXPECT_EQ(*ActivationFromName("linear"), Activation::kIdentity);
  const absl::StatusOr<Activation> bad = ActivationFromName("sigmoid");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(bad.status().message(), HasSubstr("sigmoid"));
  EXPECT_FALSE(IsValidActivation(3));
}

TEST(ActivationTest, ForwardAndDerivativeOnAMatrix) {
  Eigen::MatrixXd z(2, 3);
  z << -2.0, 0.0, 0.5, 1.5, -0.25, 3.0;
  Eigen::MatrixXd relu = z;
  ActivateInPlace(Activation::kRelu, relu);
  Eigen::MatrixXd expected_relu(2, 3);
  expected_relu << 0.0, 0.0, 0.5, 1.5, 0.0, 3.0;
  EXPECT_EQ(relu, expected_relu);

  Eigen::MatrixXd derivative(2, 3);
  DerivativeFromOutput(Activation::kRelu, relu, derivative);
  Eigen::MatrixXd expected_relu_derivative(2, 3);
  expected_relu_derivative << 0.0, 0.0, 1.0, 1.0, 0.0, 1.0;  // f'(0) = 0, as PyTorch
  EXPECT_EQ(derivative, expected_relu_derivative);

  Eigen::MatrixXd tanh = z;
  ActivateInPlace(Activation::kTanh, tanh);
  DerivativeFromOutput(Activation::kTanh, tanh, derivative);
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    EXPECT_NEAR(tanh(i), std::tanh(z(i)), 1e-15);
    EXPECT_NEAR(derivative(i), 1.0 / (std::cosh(z(i)) * std::cosh(z(i))), 1e-15);
  }

  Eigen::MatrixXd identity = z;
  ActivateInPlace(Activation::kIdentity, identity);
  EXPECT_EQ(identity, z);
  DerivativeFromOutput(Activation::kIdentity, identity, derivative);
  EXPECT_EQ(derivative, Eigen::MatrixXd::Ones(2, 3));

  Eigen::MatrixXd grad = Eigen::MatrixXd::Constant(2, 3, 2.0);
  MultiplyByDerivative(Activation::kRelu, relu, grad);
  EXPECT_EQ(grad, 2.0 * expected_relu_derivative);
}

TEST(MlpTest, CreateReportsItsShape) {
  const absl::StatusOr<Mlp> net =
      Mlp::Create(Config(4, {64, 64}, 2, Activation::kTanh, Activation::kTanh), 1);
  ASSERT_TRUE(net.ok()) << net.status();
  EXPECT_EQ(net->input_size(), 4);
  EXPECT_EQ(net->output_size(), 2);
  EXPECT_EQ(net->num_layers(), 3);
  EXPECT_EQ(net->layer_sizes(), (std::vector<int>{4, 64, 64, 2}));
  EXPECT_EQ(net->num_parameters(), 4 * 64 + 64 + 64 * 64 + 64 + 64 * 2 + 2);
  EXPECT_EQ(net->Parameters().size(), 4610u);
  EXPECT_EQ(net->Gradients().size(), 4610u);
  EXPECT_EQ(net->ShapeString(), "4-64-64-2 tanh/tanh");
  for (const float g : net->Gradients()) EXPECT_EQ(g, 0.0f);
}

TEST(MlpTest, CreateRejectsBadConfigs) {
  struct Case {
    MlpConfig config;
    std::string message;
  };
  MlpConfig huge = Config(1 << 20, {1 << 10}, 1);
  MlpConfig deep = Config(2, std::vector<int>(63, 2), 1);
  MlpConfig negative_bound = Config(2, {3}, 1);
  negative_bound.output_init_bound = -1.0;
  MlpConfig nan_bound = Config(2, {3}, 1);
  nan_bound.output_init_bound = std::nan("");
  MlpConfig bad_activation = Config(2, {3}, 1);
  bad_activation.output_activation = static_cast<Activation>(7);
  const std::vector<Case> cases = {
      {Config(0, {4}, 1), "input size is 0"},
      {Config(3, {4}, -2), "output size is -2"},
      {Config(3, {4, 0}, 1), "hidden size 1 is 0"},
      {Config(3, {(1 << 20) + 1}, 1), "hidden size 0 is 1048577"},
      {huge, "more than the limit"},
      {deep, "2 to 64 layer sizes"},
      {negative_bound, "output_init_bound"},
      {nan_bound, "output_init_bound"},
      {bad_activation, "activation value 7"},
  };
  for (const Case& c : cases) {
    const absl::StatusOr<MlpD> net = MlpD::Create(c.config, 0);
    EXPECT_EQ(net.status().code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_THAT(net.status().message(), HasSubstr(c.message));
  }
}

TEST(MlpTest, NoHiddenLayerIsAnAffineMap) {
  absl::StatusOr<MlpD> net = MlpD::Create(Config(3, {}, 2), 5);
  ASSERT_TRUE(net.ok()) << net.status();
  EXPECT_EQ(net->num_layers(), 1);
  const Eigen::MatrixXd x = RandomMatrix<double>(3, 4, 9);
  const Eigen::MatrixXd expected = (net->Weights(0) * x).colwise() + net->Biases(0);
  const absl::StatusOr<MlpD::ConstMatrixMap> y = net->Forward(x);
  ASSERT_TRUE(y.ok()) << y.status();
  EXPECT_TRUE(y->isApprox(expected, 1e-15));
}

TEST(MlpTest, InitialisationIsDeterministicAndDiffersAcrossSeeds) {
  const MlpConfig config = Config(6, {12, 24, 48, 24, 12}, 3);
  const MlpD a = *MlpD::Create(config, 42);
  const MlpD b = *MlpD::Create(config, 42);
  const MlpD c = *MlpD::Create(config, 43);
  EXPECT_TRUE(BitEqual(a.Parameters(), b.Parameters()));
  int equal = 0;
  for (size_t i = 0; i < a.Parameters().size(); ++i)
    equal += a.Parameters()[i] == c.Parameters()[i];
  EXPECT_EQ(equal, 0);
}

TEST(MlpTest, InitialisationIsPyTorchsDefaultInRowMajorDrawOrder) {
  const MlpD net = *MlpD::Create(Config(3, {5}, 2), 7);
  Rng rng(7);
  for (int layer = 0; layer < net.num_layers(); ++layer) {
    const double bound = 1.0 / std::sqrt(net.layer_sizes()[layer]);
    const auto w = net.Weights(layer);
    for (Eigen::Index r = 0; r < w.rows(); ++r) {
      for (Eigen::Index c = 0; c < w.cols(); ++c) {
        EXPECT_EQ(w(r, c), rng.Uniform(-bound, bound)) << layer << " " << r << " " << c;
      }
    }
    const auto b = net.Biases(layer);
    for (Eigen::Index r = 0; r < b.size(); ++r) EXPECT_EQ(b(r), rng.Uniform(-bound, bound));
  }
}

TEST(MlpTest, InitialisationBoundsAndOutputInitBound) {
  MlpConfig config = Config(100, {400, 300}, 1, Activation::kRelu, Activation::kTanh);
  config.output_init_bound = 3e-3;
  const MlpD net = *MlpD::Create(config, 3);
  for (int layer = 0; layer < net.num_layers(); ++layer) {
    const double bound =
        layer == 2 ? 3e-3 : 1.0 / std::sqrt(static_cast<double>(net.layer_sizes()[layer]));
    const double w_max = net.Weights(layer).cwiseAbs().maxCoeff();
    const double b_max = net.Biases(layer).cwiseAbs().maxCoeff();
    EXPECT_LE(w_max, bound);
    EXPECT_LE(b_max, bound);
    EXPECT_GT(w_max, 0.95 * bound) << "draws should fill the range";
  }
}

TEST(MlpTest, FloatAndDoubleNetworksOfOneSeedHoldTheSameNumbers) {
  const MlpConfig config = Config(4, {64, 64}, 2);
  const Mlp f = *Mlp::Create(config, 11);
  const MlpD d = *MlpD::Create(config, 11);
  for (size_t i = 0; i < f.Parameters().size(); ++i) {
    ASSERT_EQ(f.Parameters()[i], static_cast<float>(d.Parameters()[i]));
  }
}

TEST(MlpTest, ParametersAreLayerByLayerColumnMajorWeightsThenBiases) {
  MlpD net = *MlpD::Create(Config(2, {3}, 1), 0);
  ASSERT_EQ(net.num_parameters(), 2 * 3 + 3 + 3 * 1 + 1);
  for (size_t i = 0; i < net.Parameters().size(); ++i) net.Parameters()[i] = static_cast<double>(i);
  Eigen::MatrixXd w0(3, 2);
  w0 << 0, 3, 1, 4, 2, 5;
  EXPECT_EQ(net.Weights(0), w0);
  EXPECT_EQ(net.Biases(0), Eigen::Vector3d(6, 7, 8));
  EXPECT_EQ(net.Weights(1), Eigen::RowVector3d(9, 10, 11));
  EXPECT_EQ(net.Biases(1)(0), 12);
  net.Weights(1)(0, 2) = -1.0;
  EXPECT_EQ(net.Parameters()[11], -1.0);
  net.WeightGradients(0)(1, 0) = 5.0;
  net.BiasGradients(1)(0) = 6.0;
  EXPECT_EQ(net.Gradients()[1], 5.0);
  EXPECT_EQ(net.Gradients()[12], 6.0);
}

// A 2-2-1 network with hand-set parameters: y = w1 . relu(W0 x + b0) + b1.
TEST(MlpTest, ForwardOnAHandComputedCase) {
  MlpD net = *MlpD::Create(Config(2, {2}, 1), 0);
  net.Weights(0) << 1.0, -1.0, 0.5, 2.0;
  net.Biases(0) << 0.0, -1.0;
  net.Weights(1) << 2.0, -3.0;
  net.Biases(1) << 0.25;
  Eigen::MatrixXd x(2, 3);  // three samples, one per column
  x << 1.0, 0.0, 2.0,       //
      0.5, 1.0, -1.0;
  // Sample 0: z = (0.5, 0.5) -> y = 1 - 1.5 + 0.25 = -0.25.
  // Sample 1: z = (-1, 1) -> h = (0, 1) -> y = -3 + 0.25 = -2.75.
  // Sample 2: z = (3, -2) -> h = (3, 0) -> y = 6 + 0.25 = 6.25.
  const absl::StatusOr<MlpD::ConstMatrixMap> y = net.Forward(x);
  ASSERT_TRUE(y.ok()) << y.status();
  ASSERT_EQ(y->rows(), 1);
  ASSERT_EQ(y->cols(), 3);
  EXPECT_EQ((*y)(0, 0), -0.25);
  EXPECT_EQ((*y)(0, 1), -2.75);
  EXPECT_EQ((*y)(0, 2), 6.25);

  // Backward with dL/dy = 1 for sample 2 only: dL/dx = W0^T (w1 .* [z > 0]) = W0^T (2, 0).
  Eigen::MatrixXd grad_out(1, 3);
  grad_out << 0.0, 0.0, 1.0;
  const absl::StatusOr<MlpD::ConstMatrixMap> dx = net.Backward(grad_out);
  ASSERT_TRUE(dx.ok()) << dx.status();
  EXPECT_EQ(dx->col(2), Eigen::Vector2d(2.0, -2.0));
  EXPECT_EQ(dx->col(0), Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(net.BiasGradients(1)(0), 1.0);
  EXPECT_EQ(net.WeightGradients(1), Eigen::RowVector2d(3.0, 0.0));
  EXPECT_EQ(net.BiasGradients(0), Eigen::Vector2d(2.0, 0.0));
}

TEST(MlpTest, ShapeErrors) {
  MlpD net = *MlpD::Create(Config(3, {4}, 2), 0);
  const absl::StatusOr<MlpD::ConstMatrixMap> before = net.Backward(Eigen::MatrixXd::Zero(2, 1));
  EXPECT_EQ(before.status().code(), absl::StatusCode::kFailedPrecondition);

  const absl::StatusOr<MlpD::ConstMatrixMap> wrong_rows = net.Forward(Eigen::MatrixXd::Zero(4, 5));
  EXPECT_EQ(wrong_rows.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(wrong_rows.status().message(), HasSubstr("4 rows"));

  ASSERT_TRUE(net.Forward(Eigen::MatrixXd::Zero(3, 5)).ok());
  const absl::StatusOr<MlpD::ConstMatrixMap> wrong_batch =
      net.Backward(Eigen::MatrixXd::Zero(2, 4));
  EXPECT_EQ(wrong_batch.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(wrong_batch.status().message(), HasSubstr("2 x 5"));
  EXPECT_EQ(net.InputGradient(Eigen::MatrixXd::Zero(1, 5)).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(MlpTest, EmptyBatch) {
  MlpD net = *MlpD::Create(Config(3, {4}, 2), 0);
  const absl::StatusOr<MlpD::ConstMatrixMap> y = net.Forward(Eigen::MatrixXd::Zero(3, 0));
  ASSERT_TRUE(y.ok()) << y.status();
  EXPECT_EQ(y->cols(), 0);
  const absl::StatusOr<MlpD::ConstMatrixMap> dx = net.Backward(Eigen::MatrixXd::Zero(2, 0));
  ASSERT_TRUE(dx.ok()) << dx.status();
  EXPECT_EQ(dx->cols(), 0);
  for (const double g : net.Gradients()) EXPECT_EQ(g, 0.0);
}

// The workspace is sized for the largest batch and reused: a smaller batch after a larger one
// (the act-then-train pattern) gives what a fresh network gives, bit for bit.
TEST(MlpTest, SmallerBatchAfterALargerOneReusesTheWorkspace) {
  const MlpConfig config = Config(4, {8, 8}, 3, Activation::kTanh, Activation::kIdentity);
  MlpD fresh = *MlpD::Create(config, 1);
  MlpD reused = fresh;
  const Eigen::MatrixXd big = RandomMatrix<double>(4, 16, 2);
  const Eigen::MatrixXd small = RandomMatrix<double>(4, 3, 3);
  const Eigen::MatrixXd grad = RandomMatrix<double>(3, 3, 4);
  ASSERT_TRUE(reused.Forward(big).ok());
  ASSERT_TRUE(reused.Backward(RandomMatrix<double>(3, 16, 5)).ok());
  reused.ZeroGrad();

  const Eigen::MatrixXd y_fresh = *fresh.Forward(small);
  const Eigen::MatrixXd y_reused = *reused.Forward(small);
  EXPECT_EQ(y_fresh, y_reused);
  const Eigen::MatrixXd dx_fresh = *fresh.Backward(grad);
  const Eigen::MatrixXd dx_reused = *reused.Backward(grad);
  EXPECT_EQ(dx_fresh, dx_reused);
  EXPECT_TRUE(BitEqual(fresh.Gradients(), reused.Gradients()));

  // Column j of a batch is the output for sample j alone.
  const Eigen::MatrixXd batch_out = *fresh.Forward(big);
  for (Eigen::Index j = 0; j < big.cols(); ++j) {
    const Eigen::MatrixXd one = *fresh.Forward(big.col(j));
    EXPECT_TRUE(one.isApprox(batch_out.col(j), 1e-14)) << j;
  }
}

// Layers wide enough that Forward and Backward tile their products (see Multiply in mlp.cc:
// depth beyond 128 doubles / 256 floats, sides beyond the budget) give what one plain Eigen
// product per layer gives.
template <typename T>
void CheckWideLayersAgainstPlainProducts(double tolerance) {
  BasicMlp<T> net = *BasicMlp<T>::Create(Config(3, {300, 300}, 2, Activation::kTanh), 4);
  const MatrixX<T> x = RandomMatrix<T>(3, 70, 1);
  const MatrixX<T> g = RandomMatrix<T>(2, 70, 2);
  std::vector<MatrixX<T>> a = {x};
  for (int l = 0; l < net.num_layers(); ++l) {
    MatrixX<T> z = (net.Weights(l) * a.back()).colwise() + net.Biases(l);
    if (l + 1 < net.num_layers()) z = z.array().tanh().matrix();
    a.push_back(z);
  }
  const MatrixX<T> y = *net.Forward(x);
  EXPECT_TRUE(y.isApprox(a.back(), static_cast<T>(tolerance)));

  const MatrixX<T> dx = *net.Backward(g);
  MatrixX<T> delta = g;
  for (int l = net.num_layers() - 1; l >= 0; --l) {
    const MatrixX<T> dw = delta * a[l].transpose();
    EXPECT_TRUE(net.WeightGradients(l).isApprox(dw, static_cast<T>(tolerance))) << l;
    MatrixX<T> previous = net.Weights(l).transpose() * delta;
    if (l > 0) previous.array() *= 1 - a[l].array().square();
    delta = previous;
  }
  EXPECT_TRUE(dx.isApprox(delta, static_cast<T>(tolerance)));
}

TEST(MlpTest, WideLayersMatchPlainProductsInDouble) {
  CheckWideLayersAgainstPlainProducts<double>(1e-13);
}

TEST(MlpTest, WideLayersMatchPlainProductsInFloat) {
  CheckWideLayersAgainstPlainProducts<float>(1e-5);
}

TEST(MlpTest, InputFromABlockWithAnOuterStride) {
  MlpD net = *MlpD::Create(Config(2, {4}, 1), 0);
  const Eigen::MatrixXd wide = RandomMatrix<double>(5, 6, 1);
  const Eigen::MatrixXd copy = wide.middleRows(1, 2);
  const Eigen::MatrixXd from_copy = *net.Forward(copy);
  const Eigen::MatrixXd from_block = *net.Forward(wide.middleRows(1, 2));
  EXPECT_EQ(from_copy, from_block);
}

TEST(MlpTest, BackwardAccumulatesAndZeroGradClears) {
  MlpD net = *MlpD::Create(Config(3, {5}, 2), 0);
  const Eigen::MatrixXd x = RandomMatrix<double>(3, 4, 1);
  const Eigen::MatrixXd g = RandomMatrix<double>(2, 4, 2);
  ASSERT_TRUE(net.Forward(x).ok());
  ASSERT_TRUE(net.Backward(g).ok());
  const std::vector<double> once(net.Gradients().begin(), net.Gradients().end());
  ASSERT_TRUE(net.Backward(g).ok());
  for (size_t i = 0; i < once.size(); ++i) EXPECT_DOUBLE_EQ(net.Gradients()[i], 2.0 * once[i]);
  net.ZeroGrad();
  for (const double v : net.Gradients()) EXPECT_EQ(v, 0.0);
}

TEST(MlpTest, InputGradientMatchesBackwardAndLeavesGradientsAlone) {
  MlpD net = *MlpD::Create(Config(3, {5, 5}, 1, Activation::kRelu, Activation::kIdentity), 4);
  const Eigen::MatrixXd x = RandomMatrix<double>(3, 6, 1);
  const Eigen::MatrixXd g = RandomMatrix<double>(1, 6, 2);
  ASSERT_TRUE(net.Forward(x).ok());
  const Eigen::MatrixXd input_only = *net.InputGradient(g);
  for (const double v : net.Gradients()) EXPECT_EQ(v, 0.0);
  const Eigen::MatrixXd with_params = *net.Backward(g);
  EXPECT_EQ(input_only, with_params);
}

TEST(MlpTest, CopiesAreIndependent) {
  MlpD a = *MlpD::Create(Config(3, {5}, 2), 0);
  MlpD b = a;
  b.Parameters()[0] += 1.0;
  EXPECT_NE(a.Parameters()[0], b.Parameters()[0]);
  ASSERT_TRUE(b.Forward(RandomMatrix<double>(3, 2, 1)).ok());
  EXPECT_EQ(a.Backward(Eigen::MatrixXd::Zero(2, 2)).status().code(),
            absl::StatusCode::kFailedPrecondition);
  MlpD moved = std::move(b);
  EXPECT_EQ(moved.num_parameters(), a.num_parameters());
}

TEST(MlpTest, HardUpdateCopiesExactly) {
  const MlpConfig config = Config(4, {6, 6}, 2);
  const MlpD source = *MlpD::Create(config, 1);
  MlpD target = *MlpD::Create(config, 2);
  ASSERT_TRUE(target.CopyFrom(source).ok());
  EXPECT_TRUE(BitEqual(target.Parameters(), source.Parameters()));
}

TEST(MlpTest, SoftUpdateIsPolyakAveraging) {
  const MlpConfig config = Config(4, {6, 6}, 2);
  const MlpD source = *MlpD::Create(config, 1);
  const MlpD original = *MlpD::Create(config, 2);
  MlpD target = original;
  ASSERT_TRUE(target.SoftUpdateFrom(source, 0.005).ok());
  for (size_t i = 0; i < target.Parameters().size(); ++i) {
    EXPECT_DOUBLE_EQ(target.Parameters()[i],
                     0.005 * source.Parameters()[i] + 0.995 * original.Parameters()[i]);
  }
  target = original;
  ASSERT_TRUE(target.SoftUpdateFrom(source, 0.0).ok());
  EXPECT_TRUE(BitEqual(target.Parameters(), original.Parameters()));
  ASSERT_TRUE(target.SoftUpdateFrom(source, 1.0).ok());
  EXPECT_TRUE(BitEqual(target.Parameters(), source.Parameters()));

  // Repeated soft updates converge on the source: (1 - tau)^n of the gap remains.
  target = original;
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(target.SoftUpdateFrom(source, 0.1).ok());
  for (size_t i = 0; i < target.Parameters().size(); ++i) {
    const double gap = original.Parameters()[i] - source.Parameters()[i];
    EXPECT_NEAR(target.Parameters()[i] - source.Parameters()[i], std::pow(0.9, 100) * gap, 1e-12);
  }
}

TEST(MlpTest, TargetUpdatesRejectOtherShapesAndBadTau) {
  const MlpD source = *MlpD::Create(Config(4, {6}, 2), 1);
  MlpD other_size = *MlpD::Create(Config(4, {7}, 2), 1);
  MlpD other_activation = *MlpD::Create(Config(4, {6}, 2, Activation::kTanh), 1);
  const std::vector<double> before(other_size.Parameters().begin(), other_size.Parameters().end());
  const absl::Status copy = other_size.CopyFrom(source);
  EXPECT_EQ(copy.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(copy.message(), HasSubstr("4-6-2 relu/identity"));
  EXPECT_THAT(copy.message(), HasSubstr("4-7-2 relu/identity"));
  EXPECT_EQ(other_size.SoftUpdateFrom(source, 0.5).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(std::equal(before.begin(), before.end(), other_size.Parameters().begin()));
  EXPECT_EQ(other_activation.CopyFrom(source).code(), absl::StatusCode::kInvalidArgument);

  MlpD target = source;
  EXPECT_EQ(target.SoftUpdateFrom(source, -0.1).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(target.SoftUpdateFrom(source, 1.5).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(target.SoftUpdateFrom(source, std::nan("")).code(), absl::StatusCode::kInvalidArgument);
}

TEST(MlpSaveTest, SerializeRoundTripIsBitExact) {
  const MlpConfig config = Config(6, {12, 24, 48, 24, 12}, 3, Activation::kTanh, Activation::kTanh);
  const Mlp net = *Mlp::Create(config, 5);
  const std::string bytes = SerializeMlp(net);
  EXPECT_EQ(bytes.size(), 36 + 4 * 7 + 4 * static_cast<size_t>(net.num_parameters()) + 8);
  EXPECT_EQ(bytes.substr(0, 8), "GYMRPCNN");

  const absl::StatusOr<Mlp> restored = MlpFromBytes<float>(bytes);
  ASSERT_TRUE(restored.ok()) << restored.status();
  EXPECT_TRUE(restored->SameShape(net));
  EXPECT_TRUE(BitEqual(restored->Parameters(), net.Parameters()));
  EXPECT_EQ(SerializeMlp(*restored), bytes);

  Mlp other = *Mlp::Create(config, 6);
  ASSERT_TRUE(DeserializeMlp(bytes, &other).ok());
  EXPECT_TRUE(BitEqual(other.Parameters(), net.Parameters()));
}

TEST(MlpSaveTest, SpecialValuesRoundTripBitExactly) {
  MlpD net = *MlpD::Create(Config(1, {}, 3), 0);
  const double values[] = {-0.0,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(),
                           1e308,
                           -1.0 / 3.0};
  for (size_t i = 0; i < net.Parameters().size(); ++i) net.Parameters()[i] = values[i];
  const MlpD restored = *MlpFromBytes<double>(SerializeMlp(net));
  EXPECT_TRUE(BitEqual(restored.Parameters(), net.Parameters()));
}

TEST(MlpSaveTest, SaveAndLoadAFile) {
  const std::string path = TempPath("net.gnn");
  const Mlp net = *Mlp::Create(Config(4, {64, 64}, 2), 9);
  ASSERT_TRUE(SaveMlp(net, path).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::ifstream in(path, std::ios::binary);
  const std::string on_disk((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(on_disk, SerializeMlp(net));

  Mlp loaded = *Mlp::Create(Config(4, {64, 64}, 2), 10);
  ASSERT_TRUE(LoadMlp(path, &loaded).ok());
  EXPECT_TRUE(BitEqual(loaded.Parameters(), net.Parameters()));
  const absl::StatusOr<Mlp> from_file = MlpFromFile<float>(path);
  ASSERT_TRUE(from_file.ok()) << from_file.status();
  EXPECT_TRUE(BitEqual(from_file->Parameters(), net.Parameters()));

  // Saving over an existing file replaces it.
  const Mlp second = *Mlp::Create(Config(4, {64, 64}, 2), 11);
  ASSERT_TRUE(SaveMlp(second, path).ok());
  ASSERT_TRUE(LoadMlp(path, &loaded).ok());
  EXPECT_TRUE(BitEqual(loaded.Parameters(), second.Parameters()));
}

TEST(MlpSaveTest, FileErrorsNameThePath) {
  Mlp net = *Mlp::Create(Config(2, {3}, 1), 0);
  const std::string missing = TempPath("does_not_exist.gnn");
  const absl::Status load = LoadMlp(missing, &net);
  EXPECT_EQ(load.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(load.message(), HasSubstr(missing));
  EXPECT_EQ(MlpFromFile<float>(missing).status().code(), absl::StatusCode::kNotFound);
  const absl::Status save = SaveMlp(net, TempPath("no_such_dir/net.gnn"));
  EXPECT_FALSE(save.ok());
  EXPECT_THAT(save.message(), HasSubstr("no_such_dir"));

  const std::string garbage_path = TempPath("garbage.gnn");
  std::ofstream(garbage_path, std::ios::binary) << "hello, not a network";
  const absl::Status garbage = LoadMlp(garbage_path, &net);
  EXPECT_EQ(garbage.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(garbage.message(), HasSubstr(garbage_path));
  EXPECT_THAT(garbage.message(), HasSubstr("GYMRPCNN"));
}

TEST(MlpSaveTest, LoadingAnotherShapeIsAnErrorNamingBothShapes) {
  const std::string bytes = SerializeMlp(*Mlp::Create(Config(4, {64, 64}, 2), 0));
  Mlp smaller = *Mlp::Create(Config(4, {64}, 2), 0);
  const std::vector<float> before(smaller.Parameters().begin(), smaller.Parameters().end());
  const absl::Status status = DeserializeMlp(bytes, &smaller);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("4-64-64-2 relu/identity"));
  EXPECT_THAT(status.message(), HasSubstr("4-64-2 relu/identity"));
  EXPECT_TRUE(std::equal(before.begin(), before.end(), smaller.Parameters().begin()));

  Mlp tanh_output = *Mlp::Create(Config(4, {64, 64}, 2, Activation::kRelu, Activation::kTanh), 0);
  EXPECT_THAT(DeserializeMlp(bytes, &tanh_output).message(), HasSubstr("relu/tanh"));

  MlpD double_net = *MlpD::Create(Config(4, {64, 64}, 2), 0);
  const absl::Status scalar = DeserializeMlp(bytes, &double_net);
  EXPECT_EQ(scalar.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(scalar.message(), HasSubstr("float32"));
  EXPECT_EQ(MlpFromBytes<double>(bytes).status().code(), absl::StatusCode::kInvalidArgument);
}

// Every truncation and every single flipped bit of a saved network is an error, never a crash
// or a silently different network.
TEST(MlpSaveTest, EveryTruncationAndEveryBitFlipIsAnError) {
  Mlp net = *Mlp::Create(Config(2, {3}, 1, Activation::kTanh, Activation::kTanh), 0);
  const std::string bytes = SerializeMlp(net);
  const std::vector<float> before(net.Parameters().begin(), net.Parameters().end());
  for (size_t length = 0; length < bytes.size(); ++length) {
    const absl::Status status = DeserializeMlp(absl::string_view(bytes).substr(0, length), &net);
    EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss) << length << ": " << status;
    EXPECT_FALSE(MlpFromBytes<float>(bytes.substr(0, length)).ok());
  }
  for (size_t byte = 0; byte < bytes.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string flipped = bytes;
      flipped[byte] = static_cast<char>(flipped[byte] ^ (1 << bit));
      const absl::Status status = DeserializeMlp(flipped, &net);
      EXPECT_FALSE(status.ok()) << byte << " " << bit;
      EXPECT_FALSE(MlpFromBytes<float>(flipped).ok()) << byte << " " << bit;
    }
  }
  EXPECT_TRUE(std::equal(before.begin(), before.end(), net.Parameters().begin()));

  const absl::Status trailing = DeserializeMlp(bytes + "x", &net);
  EXPECT_EQ(trailing.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(trailing.message(), HasSubstr("1 trailing bytes"));
  const absl::Status truncated =
      DeserializeMlp(absl::string_view(bytes).substr(0, bytes.size() - 5), &net);
  EXPECT_THAT(truncated.message(), HasSubstr("truncated"));
}

TEST(MlpSaveTest, HeaderFieldsAreChecked) {
  const std::string bytes = SerializeMlp(*Mlp::Create(Config(2, {3}, 1), 0));
  const auto with_u32 = [&](size_t offset, uint32_t value) {
    std::string out = bytes;
    for (int i = 0; i < 4; ++i) out[offset + i] = static_cast<char>((value >> (8 * i)) & 0xff);
    return out;
  };
  struct Case {
    size_t offset;
    uint32_t value;
    std::string message;
  };
  MlpConfig bad_activation = Config(2, {3}, 1);
  bad_activation.output_activation = static_cast<Activation>(7);
  const std::vector<Case> cases = {
      {8, 2, "format version 2"},
      {12, 2, "scalar size 2"},
      {16, 7, "hidden activation code 7"},
      {20, 9, "output activation code 9"},
      {24, 1, "1 layer sizes"},
      {24, 1000, "1000 layer sizes"},
      {28, 0, "layer size 0 is 0"},
      {32, 3000000, "layer size 1 is 3000000"},
      {40, 12, "parameter count 12"},
  };
  for (const Case& c : cases) {
    const absl::StatusOr<Mlp> net = MlpFromBytes<float>(with_u32(c.offset, c.value));
    EXPECT_FALSE(net.ok()) << c.message;
    EXPECT_THAT(net.status().message(), HasSubstr(c.message));
  }
  // A header that names a larger network than the file holds is a truncation.
  const absl::StatusOr<Mlp> bigger = MlpFromBytes<float>(with_u32(32, 4));
  EXPECT_THAT(bigger.status().message(), HasSubstr("parameter count"));
}

}  // namespace
}  // namespace gymrpc::nn
