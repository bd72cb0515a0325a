// BasicAdam against steps computed by hand from PyTorch's update rule, and ClipGradNorm.
#include "rl/nn/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gmock/gmock.h"
#include "rl/nn/mlp.h"

namespace gymrpc::nn {
namespace {

using ::testing::HasSubstr;
using AdamD = BasicAdam<double>;

// Three parameters (1, -2, 0.5) with defaults (lr 1e-3, betas 0.9 / 0.999, eps 1e-8) and
// gradients (0.5, -1, 0), (-1, 2, 0), (0.25, 3, 1e-3).
//
// Step 1: m = 0.1 g, v = 0.001 g^2, so the bias-corrected m / sqrt(v) = g / |g| and each
// parameter with g != 0 moves by lr |g| / (|g| + eps) against its gradient:
//   1 - 1e-3 * 0.5 / (0.5 + 1e-8) = 0.99900000002,  -2 + 1e-3 / (1 + 1e-8) = -1.99900000001;
// the third has m = v = 0 and does not move.
// Step 2, first parameter: m = 0.9 * 0.05 + 0.1 * -1 = -0.055, v = 0.999 * 0.00025 + 0.001 =
//   0.00124975; p += 1e-3 * (0.055 / 0.19) / (sqrt(0.00124975 / 0.001999) + 1e-8)
//   = 0.99900000002 + 0.00036610352 = 0.99936610354.
// Step 3, third parameter (its first gradient): m = 1e-4, v = 1e-9, bias corrections 0.271 and
//   0.002997: p -= 1e-3 * (1e-4 / 0.271) / (sqrt(1e-9 / 0.002997) + 1e-8) = 0.49936119746.
TEST(AdamTest, FirstStepsMatchHandComputedValues) {
  std::vector<double> params = {1.0, -2.0, 0.5};
  absl::StatusOr<AdamD> adam = AdamD::Create(3, AdamOptions{});
  ASSERT_TRUE(adam.ok()) << adam.status();
  const std::vector<std::vector<double>> grads = {
      {0.5, -1.0, 0.0}, {-1.0, 2.0, 0.0}, {0.25, 3.0, 1e-3}};
  const std::vector<std::vector<double>> expected = {
      {0.99900000002, -1.9990000000099999, 0.5},
      {0.9993661035424056, -1.9993661035347206, 0.5},
      {0.9995027942033897, -2.0000474626909526, 0.49936119745945434}};
  for (size_t step = 0; step < grads.size(); ++step) {
    ASSERT_TRUE(adam->Step(params, grads[step]).ok());
    EXPECT_EQ(adam->step_count(), static_cast<int64_t>(step + 1));
    for (size_t i = 0; i < params.size(); ++i) {
      EXPECT_NEAR(params[i], expected[step][i], 1e-15) << "step " << step + 1 << " param " << i;
    }
  }
}

TEST(AdamTest, FloatFollowsDouble) {
  std::vector<float> params = {1.0f, -2.0f, 0.5f};
  BasicAdam<float> adam = *BasicAdam<float>::Create(3, AdamOptions{});
  ASSERT_TRUE(adam.Step(params, std::vector<float>{0.5f, -1.0f, 0.0f}).ok());
  EXPECT_FLOAT_EQ(params[0], 0.999f);
  EXPECT_FLOAT_EQ(params[1], -1.999f);
  EXPECT_EQ(params[2], 0.5f);
}

TEST(AdamTest, OptionsAndResetAndLearningRate) {
  AdamOptions options;
  options.learning_rate = 0.1;
  std::vector<double> params = {0.0};
  AdamD adam = *AdamD::Create(1, options);
  ASSERT_TRUE(adam.Step(params, std::vector<double>{2.0}).ok());
  EXPECT_NEAR(params[0], -0.1, 1e-9);
  ASSERT_TRUE(adam.SetLearningRate(0.01).ok());
  EXPECT_EQ(adam.options().learning_rate, 0.01);
  adam.Reset();
  EXPECT_EQ(adam.step_count(), 0);
  // After Reset the next step is again a first step: a move of lr against the gradient.
  ASSERT_TRUE(adam.Step(params, std::vector<double>{-5.0}).ok());
  EXPECT_NEAR(params[0], -0.09, 1e-9);
  EXPECT_FALSE(adam.SetLearningRate(-1.0).ok());
}

TEST(AdamTest, StepsAnMlpFromItsGradients) {
  MlpConfig config;
  config.input_size = 3;
  config.hidden_sizes = {4};
  config.output_size = 2;
  BasicMlp<double> net = *BasicMlp<double>::Create(config, 0);
  AdamD adam = *AdamD::Create(net, AdamOptions{});
  EXPECT_EQ(adam.num_parameters(), net.num_parameters());
  const std::vector<double> before(net.Parameters().begin(), net.Parameters().end());
  for (size_t i = 0; i < net.Gradients().size(); ++i) {
    net.Gradients()[i] = i % 2 == 0 ? 1.0 : -1.0;
  }
  ASSERT_TRUE(adam.Step(net).ok());
  for (size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(net.Parameters()[i], before[i] + (i % 2 == 0 ? -1e-3 : 1e-3), 1e-10);
  }
  EXPECT_EQ(net.Gradients()[0], 1.0) << "Step leaves the gradients to ZeroGrad";
}

TEST(AdamTest, RejectsBadOptionsAndSizes) {
  const auto with = [](auto field, double value) {
    AdamOptions options;
    options.*field = value;
    return AdamD::Create(1, options).status();
  };
  EXPECT_THAT(with(&AdamOptions::learning_rate, -1e-3).message(), HasSubstr("learning_rate"));
  EXPECT_THAT(with(&AdamOptions::learning_rate, std::nan("")).message(),
              HasSubstr("learning_rate"));
  EXPECT_THAT(with(&AdamOptions::beta1, 1.0).message(), HasSubstr("beta1"));
  EXPECT_THAT(with(&AdamOptions::beta2, -0.1).message(), HasSubstr("beta2"));
  EXPECT_THAT(with(&AdamOptions::epsilon, -1.0).message(), HasSubstr("epsilon"));
  EXPECT_EQ(AdamD::Create(-1, AdamOptions{}).status().code(), absl::StatusCode::kInvalidArgument);

  AdamD adam = *AdamD::Create(2, AdamOptions{});
  std::vector<double> three = {0.0, 0.0, 0.0};
  const absl::Status status = adam.Step(three, three);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("created for 2"));
  EXPECT_EQ(adam.step_count(), 0);
}

TEST(ClipGradNormTest, ScalesToMaxNormAndReturnsTheNormBefore) {
  std::vector<double> grads = {3.0, 4.0};
  const absl::StatusOr<double> norm = ClipGradNorm(std::span<double>(grads), 1.0);
  ASSERT_TRUE(norm.ok()) << norm.status();
  EXPECT_DOUBLE_EQ(*norm, 5.0);
  // torch's scale: max_norm / (norm + 1e-6).
  EXPECT_DOUBLE_EQ(grads[0], 3.0 / (5.0 + 1e-6));
  EXPECT_DOUBLE_EQ(grads[1], 4.0 / (5.0 + 1e-6));
  EXPECT_NEAR(std::hypot(grads[0], grads[1]), 1.0, 1e-6);
}

TEST(ClipGradNormTest, LeavesSmallGradientsAlone) {
  std::vector<double> grads = {3.0, 4.0};
  EXPECT_DOUBLE_EQ(*ClipGradNorm(std::span<double>(grads), 10.0), 5.0);
  EXPECT_EQ(grads, (std::vector<double>{3.0, 4.0}));
  EXPECT_DOUBLE_EQ(*ClipGradNorm(std::span<double>(grads), std::numeric_limits<double>::infinity()),
                   5.0);
  EXPECT_EQ(grads, (std::vector<double>{3.0, 4.0}));
  std::vector<double> zeros = {0.0, 0.0};
  EXPECT_EQ(*ClipGradNorm(std::span<double>(zeros), 1.0), 0.0);
  EXPECT_EQ(zeros, (std::vector<double>{0.0, 0.0}));
}

TEST(ClipGradNormTest, NormIsGlobalOverAllLayersOfAnMlp) {
  MlpConfig config;
  config.input_size = 2;
  config.hidden_sizes = {3, 3};
  config.output_size = 1;
  Mlp net = *Mlp::Create(config, 0);
  for (float& g : net.Gradients()) g = 1.0f;
  const float n = static_cast<float>(net.num_parameters());
  const absl::StatusOr<float> norm = ClipGradNorm(net, 0.5f);
  ASSERT_TRUE(norm.ok()) << norm.status();
  EXPECT_FLOAT_EQ(*norm, std::sqrt(n));
  float total = 0.0f;
  for (const float g : net.Gradients()) total += g * g;
  EXPECT_NEAR(std::sqrt(total), 0.5f, 1e-5f);
  EXPECT_FLOAT_EQ(net.BiasGradients(2)(0), 0.5f / std::sqrt(n));
}

TEST(ClipGradNormTest, RejectsNonPositiveMaxNorm) {
  std::vector<float> grads = {1.0f};
  EXPECT_EQ(ClipGradNorm(std::span<float>(grads), 0.0f).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(ClipGradNorm(std::span<float>(grads), -1.0f).ok());
  EXPECT_FALSE(ClipGradNorm(std::span<float>(grads), std::nanf("")).ok());
  EXPECT_EQ(grads[0], 1.0f);
}

}  // namespace
}  // namespace gymrpc::nn
