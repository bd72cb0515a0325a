// Slicing, joining and stacking tensors along their first dimension, and zeros of every dtype:
// what vector environments use to split a batch of actions and join their copies' answers.
#include "common/tensor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gymrpc {
namespace {

using ::testing::HasSubstr;

const Tensor kMatrix(DType::kInt32, {3, 2}, std::vector<int32_t>{1, 2, 3, 4, 5, 6});

TEST(TensorTest, RowsAreSlicesOfTheFirstDimension) {
  EXPECT_EQ(TensorRows(kMatrix, 1, 3), Tensor(DType::kInt32, {2, 2}, std::vector{3, 4, 5, 6}));
  EXPECT_EQ(TensorRows(kMatrix, 2, 2), Tensor(DType::kInt32, {0, 2}, std::vector<int32_t>{}));
  EXPECT_EQ(TensorRow(kMatrix, 0), Tensor(DType::kInt32, {2}, std::vector{1, 2}));
  const Tensor vector = Tensor::Vector(std::vector<int64_t>{7, 8, 9});
  EXPECT_EQ(TensorRows(vector, 0, 2), Tensor::Vector(std::vector<int64_t>{7, 8}));
}

TEST(TensorTest, ConcatJoinsBlocksAndUndoesRows) {
  absl::StatusOr<Tensor> joined = ConcatTensors(
      {TensorRows(kMatrix, 0, 1), TensorRows(kMatrix, 1, 1), TensorRows(kMatrix, 1, 3)});
  ASSERT_TRUE(joined.ok()) << joined.status();
  EXPECT_EQ(*joined, kMatrix);

  EXPECT_FALSE(ConcatTensors({}).ok());
  EXPECT_FALSE(ConcatTensors({Tensor::Scalar(1), Tensor::Scalar(2)}).ok());
  const Tensor other_rest(DType::kInt32, {1, 3}, std::vector{1, 2, 3});
  absl::StatusOr<Tensor> mismatched = ConcatTensors({kMatrix, other_rest});
  EXPECT_EQ(mismatched.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(mismatched.status().message()), HasSubstr("cannot join"));
  const Tensor other_dtype(DType::kInt64, {1, 2}, std::vector<int64_t>{1, 2});
  EXPECT_FALSE(ConcatTensors({kMatrix, other_dtype}).ok());
}

TEST(TensorTest, StackAddsAFirstDimension) {
  absl::StatusOr<Tensor> stacked = StackTensors({TensorRow(kMatrix, 0), TensorRow(kMatrix, 1)});
  ASSERT_TRUE(stacked.ok());
  EXPECT_EQ(*stacked, TensorRows(kMatrix, 0, 2));
}

TEST(TensorTest, ZerosOfEveryDtype) {
  for (DType dtype : {DType::kFloat32, DType::kFloat64, DType::kInt32, DType::kInt64, DType::kUint8,
                      DType::kBool}) {
    const Tensor zeros = ZeroTensor(dtype, {2, 3});
    EXPECT_EQ(zeros.dtype(), dtype);
    EXPECT_EQ(zeros.shape(), (std::vector<int64_t>{2, 3}));
    EXPECT_EQ(zeros.ToDoubles(), std::vector<double>(6, 0.0)) << DTypeName(dtype);
  }
  EXPECT_EQ(ZeroTensor(DType::kInt64, {}).size(), 1);
}

}  // namespace
}  // namespace gymrpc
