// The nn module's math, end to end: BasicMlp's backward pass (parameter and input gradients)
// against central finite differences for several shapes, both hidden activations, both output
// activations and both losses; and small regressions that only converge if the gradients are
// right. Each measured error and final loss is recorded as a test property (see them with
// --gtest_output=xml).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/rng.h"
#include "rl/nn/activation.h"
#include "rl/nn/adam.h"
#include "rl/nn/loss.h"
#include "rl/nn/mlp.h"

namespace gymrpc::nn {
namespace {

using MlpD = BasicMlp<double>;

template <typename T>
MatrixX<T> RandomMatrix(Eigen::Index rows, Eigen::Index cols, Rng& rng, double low = -1.0,
                        double high = 1.0) {
  MatrixX<T> m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = static_cast<T>(rng.Uniform(low, high));
  }
  return m;
}

// What the finite differences differentiate: sum(G .* output) (so dLoss/dOutput = G, any
// gradient a caller may pass to Backward), or a loss of the output against targets.
enum class Objective { kLinear, kMse, kHuber };

std::string ObjectiveName(Objective objective) {
  switch (objective) {
    case Objective::kLinear:
      return "Linear";
    case Objective::kMse:
      return "Mse";
    case Objective::kHuber:
      return "Huber";
  }
  return "";
}

// The objective at the network's current parameters and input x, and (if grad_output is not
// null) its gradient with respect to the output.
double Evaluate(MlpD& net, const Eigen::MatrixXd& x, Objective objective,
                const Eigen::MatrixXd& weights_or_targets, Eigen::MatrixXd* grad_output) {
  const Eigen::MatrixXd output = *net.Forward(x);
  Eigen::MatrixXd grad(output.rows(), output.cols());
  double value = 0.0;
  switch (objective) {
    case Objective::kLinear:
      value = output.cwiseProduct(weights_or_targets).sum();
      grad = weights_or_targets;
      break;
    case Objective::kMse:
      value = *MseLoss(output, weights_or_targets, grad);
      break;
    case Objective::kHuber:
      value = *HuberLoss(output, weights_or_targets, grad);
      break;
  }
  if (grad_output != nullptr) *grad_output = grad;
  return value;
}

// Which side of its kink every kinked function is on: each ReLU pre-activation (z > 0), and for
// the Huber loss each error (|d| <= 1). A finite difference whose stencil points do not all
// share the pattern of the unperturbed point straddles a kink and measures nothing: such an
// entry is skipped when it disagrees (and counted). The pre-activations come from a forward
// pass written out here from Weights() and Biases().
std::vector<bool> KinkPattern(const MlpD& net, const Eigen::MatrixXd& x, Objective objective,
                              const Eigen::MatrixXd& weights_or_targets) {
  std::vector<bool> pattern;
  Eigen::MatrixXd a = x;
  for (int layer = 0; layer < net.num_layers(); ++layer) {
    Eigen::MatrixXd z = (net.Weights(layer) * a).colwise() + net.Biases(layer);
    const Activation activation =
        layer + 1 == net.num_layers() ? net.output_activation() : net.hidden_activation();
    if (activation == Activation::kRelu) {
      for (Eigen::Index i = 0; i < z.size(); ++i) pattern.push_back(z(i) > 0.0);
    }
    ActivateInPlace(activation, z);
    a = z;
  }
  if (objective == Objective::kHuber) {
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      pattern.push_back(std::abs(a(i) - weights_or_targets(i)) <= 1.0);
    }
  }
  return pattern;
}

// Relative error with a floor, |a - n| / max(|a|, |n|, 1e-5): entries whose true gradient is
// below 1e-5 (a ReLU unit off for most of the batch) are held to an absolute error of 1e-11
// instead, since a difference quotient of an objective of order 1 cannot resolve them
// relatively.
double RelativeError(double analytic, double numeric) {
  return std::abs(analytic - numeric) / std::max({std::abs(analytic), std::abs(numeric), 1e-5});
}

// The fourth-order central difference (8 (f(h) - f(-h)) - (f(2h) - f(-2h))) / 12h: in double,
// with objectives of order 1 and h = 3e-4, its truncation error (~h^4 f^(5) / 30 ~ 1e-16 f^(5))
// is far below its round-off (~1.5 * 1e-16 / h ~ 1e-12), which leaves room under 1e-6 relative
// for gradients down to the floor. (The second-order difference would need h ~ 1e-5 and be ten
// times less precise.)
constexpr double kStep = 3e-4;
constexpr double kTolerance = 1e-6;
// At most this fraction of the entries may be skipped for straddling a kink (a wrong backward
// pass fails nearly every entry, not a few beside kinks).
constexpr double kMaxSkippedFraction = 0.1;

struct GradientCheckCase {
  int input_size;
  std::vector<int> hidden_sizes;
  int output_size;
  Activation hidden;
  Activation output;
  Objective objective;
};

std::string CaseName(const GradientCheckCase& c) {
  return absl::StrCat(c.input_size, "_", absl::StrJoin(c.hidden_sizes, "_"),
                      c.hidden_sizes.empty() ? "" : "_", c.output_size, "_",
                      ActivationName(c.hidden), "_", ActivationName(c.output), "_",
                      ObjectiveName(c.objective));
}

class GradientCheckTest : public ::testing::TestWithParam<GradientCheckCase> {};

TEST_P(GradientCheckTest, BackwardMatchesCentralDifferences) {
  const GradientCheckCase& c = GetParam();
  MlpConfig config;
  config.input_size = c.input_size;
  config.hidden_sizes = c.hidden_sizes;
  config.output_size = c.output_size;
  config.hidden_activation = c.hidden;
  config.output_activation = c.output;
  absl::StatusOr<MlpD> created = MlpD::Create(config, 1234);
  ASSERT_TRUE(created.ok()) << created.status();
  MlpD& net = *created;

  constexpr Eigen::Index kBatch = 5;
  Rng rng(99);
  const Eigen::MatrixXd x = RandomMatrix<double>(c.input_size, kBatch, rng, -2.0, 2.0);
  Eigen::MatrixXd weights_or_targets;
  if (c.objective == Objective::kLinear) {
    weights_or_targets = RandomMatrix<double>(c.output_size, kBatch, rng);
  } else {
    // Targets off the outputs by errors alternately inside and outside Huber's delta = 1.
    weights_or_targets = *net.Forward(x);
    for (Eigen::Index i = 0; i < weights_or_targets.size(); ++i) {
      const double size = i % 2 == 0 ? rng.Uniform(0.05, 0.9) : rng.Uniform(1.1, 3.0);
      weights_or_targets(i) += rng.Uniform() < 0.5 ? -size : size;
    }
  }

  Eigen::MatrixXd grad_output;
  Evaluate(net, x, c.objective, weights_or_targets, &grad_output);
  net.ZeroGrad();
  const Eigen::MatrixXd analytic_input = *net.Backward(grad_output);
  const std::vector<double> analytic(net.Gradients().begin(), net.Gradients().end());

  // The error of `analytic` against the difference quotient of the objective along
  // set(offset) (which perturbs one parameter or input entry and returns the input to use), or
  // nullopt if the error is too large but the stencil straddles a kink, so that the quotient
  // measures nothing. (Patterns are only computed then: they cost more than the quotient.)
  int skipped = 0;
  struct Checked {
    double error;
    double numeric;
  };
  const auto check = [&](double analytic_value, const auto& set) -> std::optional<Checked> {
    const double offsets[4] = {kStep, -kStep, 2 * kStep, -2 * kStep};
    double values[4];
    for (int k = 0; k < 4; ++k) {
      values[k] = Evaluate(net, set(offsets[k]), c.objective, weights_or_targets, nullptr);
    }
    const double numeric = (8 * (values[0] - values[1]) - (values[2] - values[3])) / (12 * kStep);
    const double error = RelativeError(analytic_value, numeric);
    if (error >= kTolerance) {
      const std::vector<bool> pattern = KinkPattern(net, set(0.0), c.objective, weights_or_targets);
      for (const double offset : offsets) {
        if (KinkPattern(net, set(offset), c.objective, weights_or_targets) != pattern) {
          set(0.0);
          ++skipped;
          return std::nullopt;
        }
      }
    }
    set(0.0);
    return Checked{error, numeric};
  };

  double worst_parameter = 0.0;
  for (size_t i = 0; i < analytic.size(); ++i) {
    double& p = net.Parameters()[i];
    const double saved = p;
    const std::optional<Checked> checked =
        check(analytic[i], [&](double offset) -> const Eigen::MatrixXd& {
          p = saved + offset;
          return x;
        });
    if (!checked.has_value()) continue;
    worst_parameter = std::max(worst_parameter, checked->error);
    EXPECT_LT(checked->error, kTolerance)
        << "parameter " << i << ": analytic " << analytic[i] << ", numeric " << checked->numeric;
  }

  double worst_input = 0.0;
  Eigen::MatrixXd perturbed = x;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const std::optional<Checked> checked =
          check(analytic_input(i, j), [&](double offset) -> const Eigen::MatrixXd& {
            perturbed(i, j) = x(i, j) + offset;
            return perturbed;
          });
      if (!checked.has_value()) continue;
      worst_input = std::max(worst_input, checked->error);
      EXPECT_LT(checked->error, kTolerance)
          << "input (" << i << ", " << j << "): analytic " << analytic_input(i, j) << ", numeric "
          << checked->numeric;
    }
  }
  const double entries = static_cast<double>(analytic.size() + x.size());
  EXPECT_LE(skipped, kMaxSkippedFraction * entries) << skipped << " of " << entries;
  RecordProperty("max_relative_error_parameters", absl::StrCat(worst_parameter));
  RecordProperty("max_relative_error_input", absl::StrCat(worst_input));
  RecordProperty("skipped_at_kinks", skipped);
}

std::vector<GradientCheckCase> AllCases() {
  const std::vector<std::tuple<int, std::vector<int>, int>> shapes = {
      {3, {}, 2},
      {4, {64, 64}, 2},
      {5, {12, 24, 48, 24}, 3},
      {3, {6, 12, 24, 48, 24, 12}, 1},
  };
  std::vector<GradientCheckCase> cases;
  for (const auto& [input, hidden, output] : shapes) {
    for (const Activation hidden_activation : {Activation::kRelu, Activation::kTanh}) {
      for (const Activation output_activation : {Activation::kIdentity, Activation::kTanh}) {
        for (const Objective objective : {Objective::kLinear, Objective::kMse, Objective::kHuber}) {
          cases.push_back({input, hidden, output, hidden_activation, output_activation, objective});
        }
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Shapes, GradientCheckTest, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<GradientCheckCase>& param_info) {
                           return CaseName(param_info.param);
                         });

// The float network computes what the double network does, to float precision.
TEST(FloatNetworkTest, AgreesWithTheDoubleNetwork) {
  MlpConfig config;
  config.input_size = 4;
  config.hidden_sizes = {64, 64};
  config.output_size = 2;
  config.hidden_activation = Activation::kTanh;
  Mlp f = *Mlp::Create(config, 8);
  MlpD d = *MlpD::Create(config, 8);
  Rng rng(3);
  const Eigen::MatrixXd x = RandomMatrix<double>(4, 32, rng);
  const Eigen::MatrixXd g = RandomMatrix<double>(2, 32, rng);
  const Eigen::MatrixXd yd = *d.Forward(x);
  const Eigen::MatrixXf yf = *f.Forward(x.cast<float>());
  EXPECT_LT((yf.cast<double>() - yd).cwiseAbs().maxCoeff(), 1e-5);
  const Eigen::MatrixXd dxd = *d.Backward(g);
  const Eigen::MatrixXf dxf = *f.Backward(g.cast<float>());
  EXPECT_LT((dxf.cast<double>() - dxd).cwiseAbs().maxCoeff(), 1e-5);
  double worst = 0.0;
  for (size_t i = 0; i < f.Gradients().size(); ++i) {
    worst = std::max(worst, std::abs(f.Gradients()[i] - d.Gradients()[i]));
  }
  EXPECT_LT(worst, 1e-4);
}

// Fits y = sin(x) on [-pi, pi] with minibatches of 64 from 256 training points, in float as the
// agents train, for a fixed number of Adam steps from a fixed seed; returns the MSE on a grid of
// 201 points. A network that cannot learn (a wrong gradient) stays near the initial ~0.5.
struct FitResult {
  double initial_mse;
  double final_mse;
};

FitResult FitSine(Activation hidden, bool huber, double learning_rate, int steps) {
  MlpConfig config;
  config.input_size = 1;
  config.hidden_sizes = {32, 32};
  config.output_size = 1;
  config.hidden_activation = hidden;
  Mlp net = *Mlp::Create(config, 2024);
  AdamOptions options;
  options.learning_rate = learning_rate;
  Adam adam = *Adam::Create(net, options);

  constexpr int kTrain = 256;
  constexpr int kBatch = 64;
  constexpr int kGrid = 201;
  const double pi = std::numbers::pi;
  Eigen::MatrixXf train_x(1, kTrain), train_y(1, kTrain);
  Rng rng(7);
  for (int i = 0; i < kTrain; ++i) {
    train_x(0, i) = static_cast<float>(rng.Uniform(-pi, pi));
    train_y(0, i) = std::sin(train_x(0, i));
  }
  Eigen::MatrixXf grid_x(1, kGrid), grid_y(1, kGrid);
  for (int i = 0; i < kGrid; ++i) {
    grid_x(0, i) = static_cast<float>(-pi + 2 * pi * i / (kGrid - 1));
    grid_y(0, i) = std::sin(grid_x(0, i));
  }
  Eigen::MatrixXf grid_grad(1, kGrid);
  const auto grid_mse = [&] { return *MseLoss(*net.Forward(grid_x), grid_y, grid_grad); };

  FitResult result;
  result.initial_mse = grid_mse();
  Eigen::MatrixXf batch_x(1, kBatch), batch_y(1, kBatch), grad(1, kBatch);
  for (int step = 0; step < steps; ++step) {
    for (int j = 0; j < kBatch; ++j) {
      const int64_t k = rng.Integers(0, kTrain);
      batch_x(0, j) = train_x(0, k);
      batch_y(0, j) = train_y(0, k);
    }
    const Mlp::ConstMatrixMap prediction = *net.Forward(batch_x);
    EXPECT_TRUE(
        (huber ? HuberLoss(prediction, batch_y, grad) : MseLoss(prediction, batch_y, grad)).ok());
    net.ZeroGrad();
    EXPECT_TRUE(net.Backward(grad).ok());
    EXPECT_TRUE(adam.Step(net).ok());
  }
  result.final_mse = grid_mse();
  return result;
}

TEST(RegressionTest, TanhNetworkFitsSineWithMse) {
  const FitResult fit = FitSine(Activation::kTanh, /*huber=*/false, 1e-2, 2000);
  RecordProperty("initial_mse", absl::StrCat(fit.initial_mse));
  RecordProperty("final_mse", absl::StrCat(fit.final_mse));
  EXPECT_GT(fit.initial_mse, 0.1);
  EXPECT_LT(fit.final_mse, 1e-3);
}

TEST(RegressionTest, ReluNetworkFitsSineWithHuber) {
  const FitResult fit = FitSine(Activation::kRelu, /*huber=*/true, 1e-2, 2000);
  RecordProperty("initial_mse", absl::StrCat(fit.initial_mse));
  RecordProperty("final_mse", absl::StrCat(fit.final_mse));
  EXPECT_GT(fit.initial_mse, 0.1);
  EXPECT_LT(fit.final_mse, 1e-3);
}

// XOR, the classic that no linear model fits: 2-8-1 tanh with a tanh output, full batch.
TEST(RegressionTest, LearnsXor) {
  MlpConfig config;
  config.input_size = 2;
  config.hidden_sizes = {8};
  config.output_size = 1;
  config.hidden_activation = Activation::kTanh;
  config.output_activation = Activation::kTanh;
  Mlp net = *Mlp::Create(config, 1);
  AdamOptions options;
  options.learning_rate = 0.05;
  Adam adam = *Adam::Create(net, options);
  Eigen::MatrixXf x(2, 4), y(1, 4), grad(1, 4);
  x << 0, 0, 1, 1,  //
      0, 1, 0, 1;
  y << -1, 1, 1, -1;
  float loss = 0.0f;
  for (int step = 0; step < 500; ++step) {
    loss = *MseLoss(*net.Forward(x), y, grad);
    net.ZeroGrad();
    ASSERT_TRUE(net.Backward(grad).ok());
    ASSERT_TRUE(adam.Step(net).ok());
  }
  loss = *MseLoss(*net.Forward(x), y, grad);
  RecordProperty("final_mse", absl::StrCat(loss));
  EXPECT_LT(loss, 1e-2);
  const Eigen::MatrixXf out = *net.Forward(x);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(out(0, j) > 0, y(0, j) > 0) << j;
}

}  // namespace
}  // namespace gymrpc::nn
