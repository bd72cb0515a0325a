// Tensors as nested lists (numpy's tolist()) and back.
#include "common/tensor_value.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gymrpc {
namespace {

using ::testing::HasSubstr;

TEST(TensorValueTest, NestsByShapeLikeTolist) {
  EXPECT_EQ(TensorToValue(Tensor::Scalar(int64_t{7})), Value(7));
  EXPECT_EQ(TensorToValue(Tensor::Vector(std::vector<float>{0.5f, -1.0f})), Value(List{0.5, -1.0}));
  const Tensor matrix(DType::kInt32, {2, 3}, std::vector<int32_t>{1, 2, 3, 4, 5, 6});
  EXPECT_EQ(TensorToValue(matrix), Value(List{List{1, 2, 3}, List{4, 5, 6}}));
  EXPECT_EQ(TensorToValue(Tensor(DType::kBool, {2}, std::vector<uint8_t>{1, 0})),
            Value(List{true, false}));
}

TEST(TensorValueTest, RoundTripsExactly) {
  const std::vector<Tensor> tensors = {
      Tensor(DType::kFloat32, {4}, std::vector<float>{0.1f, -2.5e-8f, 3.4e38f, 0.0f}),
      Tensor(DType::kFloat64, {2, 1}, std::vector<double>{0.1, -1e300}),
      Tensor::Scalar(int64_t{-499}),
      Tensor(DType::kUint8, {3}, std::vector<uint8_t>{0, 128, 255}),
      Tensor(DType::kBool, {}, std::vector<uint8_t>{1}),
  };
  for (const Tensor& t : tensors) {
    absl::StatusOr<Tensor> back = TensorFromValue(TensorToValue(t), t.dtype(), t.shape());
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(*back, t) << t.DebugString();
  }
}

TEST(TensorValueTest, RefusesWhatDoesNotFitTheShapeOrDtype) {
  const absl::Status shape = TensorFromValue(Value(List{1, 2}), DType::kInt64, {3}).status();
  EXPECT_EQ(shape.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(shape.message()), HasSubstr("list of 3"));
  EXPECT_EQ(TensorFromValue(Value(List{1.5}), DType::kInt64, {1}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(TensorFromValue(Value(256), DType::kUint8, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(TensorFromValue(Value("x"), DType::kFloat32, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(TensorFromValue(Value(1), DType::kBool, {}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gymrpc
