// MseLoss and HuberLoss on hand-computed cases, and their argument checks. (Their gradients
// through a network are checked against finite differences in nn_test.cc.)
#include "rl/nn/loss.h"

#include <gtest/gtest.h>

#include <cmath>

#include "gmock/gmock.h"

namespace gymrpc::nn {
namespace {

using ::testing::HasSubstr;

Eigen::MatrixXd Row(std::initializer_list<double> values) {
  Eigen::MatrixXd m(1, static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double v : values) m(0, i++) = v;
  return m;
}

TEST(MseLossTest, HandComputed) {
  // d = (0, 2, -2): loss = (0 + 4 + 4) / 3; grad = 2 d / 3.
  const Eigen::MatrixXd prediction = Row({1.0, 2.0, 3.0});
  const Eigen::MatrixXd target = Row({1.0, 0.0, 5.0});
  Eigen::MatrixXd grad(1, 3);
  const absl::StatusOr<double> loss = MseLoss(prediction, target, grad);
  ASSERT_TRUE(loss.ok()) << loss.status();
  EXPECT_DOUBLE_EQ(*loss, 8.0 / 3.0);
  EXPECT_TRUE(grad.isApprox(Row({0.0, 4.0 / 3.0, -4.0 / 3.0}), 1e-15));
}

TEST(MseLossTest, MeanIsOverAllEntries) {
  // 2 x 2, d = (1, -1, 3, 0): loss = (1 + 1 + 9 + 0) / 4; grad = 2 d / 4.
  Eigen::MatrixXd prediction(2, 2), target(2, 2), grad(2, 2), expected_grad(2, 2);
  prediction << 1.0, 3.0, -1.0, 0.5;
  target << 0.0, 0.0, 0.0, 0.5;
  expected_grad << 0.5, 1.5, -0.5, 0.0;
  EXPECT_DOUBLE_EQ(*MseLoss(prediction, target, grad), 11.0 / 4.0);
  EXPECT_EQ(grad, expected_grad);
}

TEST(MseLossTest, FloatAndAliasedGradient) {
  Eigen::MatrixXf prediction(1, 2), target(1, 2);
  prediction << 0.5f, -1.0f;
  target << 1.5f, -1.0f;
  // grad written over the target's storage.
  const absl::StatusOr<float> loss = MseLoss(prediction, target, target);
  ASSERT_TRUE(loss.ok()) << loss.status();
  EXPECT_FLOAT_EQ(*loss, 0.5f);
  EXPECT_FLOAT_EQ(target(0, 0), -1.0f);
  EXPECT_FLOAT_EQ(target(0, 1), 0.0f);
}

TEST(HuberLossTest, HandComputedWithDeltaOne) {
  // d = (0.5, -0.5, 2, -3, 1): 0.125, 0.125, 1.5, 2.5, 0.5 -> mean 0.95;
  // grad = clamp(d, -1, 1) / 5 (continuous at |d| = 1).
  const Eigen::MatrixXd prediction = Row({0.5, 0.0, 3.0, -3.0, 1.0});
  const Eigen::MatrixXd target = Row({0.0, 0.5, 1.0, 0.0, 0.0});
  Eigen::MatrixXd grad(1, 5);
  const absl::StatusOr<double> loss = HuberLoss(prediction, target, grad);
  ASSERT_TRUE(loss.ok()) << loss.status();
  EXPECT_DOUBLE_EQ(*loss, 0.95);
  EXPECT_TRUE(grad.isApprox(Row({0.1, -0.1, 0.2, -0.2, 0.2}), 1e-15));
}

TEST(HuberLossTest, HandComputedWithDeltaTwo) {
  // d = (3, 1): 2 (3 - 1) = 4 and 0.5 -> mean 2.25; grad = (2, 1) / 2.
  const Eigen::MatrixXd prediction = Row({3.0, 1.0});
  const Eigen::MatrixXd target = Row({0.0, 0.0});
  Eigen::MatrixXd grad(1, 2);
  EXPECT_DOUBLE_EQ(*HuberLoss(prediction, target, grad, 2.0), 2.25);
  EXPECT_EQ(grad, Row({1.0, 0.5}));
}

TEST(HuberLossTest, EqualsHalfMseForSmallErrors) {
  const Eigen::MatrixXd prediction = Row({0.1, -0.3, 0.7});
  const Eigen::MatrixXd target = Row({0.0, 0.0, 0.0});
  Eigen::MatrixXd huber_grad(1, 3), mse_grad(1, 3);
  EXPECT_DOUBLE_EQ(*HuberLoss(prediction, target, huber_grad),
                   0.5 * *MseLoss(prediction, target, mse_grad));
  EXPECT_TRUE(huber_grad.isApprox(0.5 * mse_grad, 1e-15));
}

TEST(LossTest, RejectsBadArguments) {
  Eigen::MatrixXd a(2, 3), b(2, 3), wrong(3, 2), empty(0, 0), grad(2, 3);
  a.setZero();
  b.setZero();
  wrong.setZero();
  const absl::StatusOr<double> mismatch = MseLoss(a, wrong, grad);
  EXPECT_EQ(mismatch.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(mismatch.status().message(), HasSubstr("target 3 x 2"));
  EXPECT_EQ(MseLoss(a, b, wrong).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(HuberLoss(a, wrong, grad).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(MseLoss(empty, empty, empty).status().message(), HasSubstr("empty"));
  EXPECT_EQ(HuberLoss(empty, empty, empty).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(HuberLoss(a, b, grad, 0.0).status().message(), HasSubstr("delta"));
  EXPECT_FALSE(HuberLoss(a, b, grad, -1.0).ok());
  EXPECT_FALSE(HuberLoss(a, b, grad, std::nan("")).ok());
}

}  // namespace
}  // namespace gymrpc::nn
