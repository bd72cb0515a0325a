#include "common/space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"

namespace gymrpc {
namespace {

using ::testing::HasSubstr;

TEST(DiscreteSpaceTest, ContainsExactlyItsIntegers) {
  const Space space = Space::Discrete(6);
  EXPECT_TRUE(space.Contains(Tensor::Scalar(int64_t{0})));
  EXPECT_TRUE(space.Contains(Tensor::Scalar(int64_t{5})));
  EXPECT_TRUE(space.Contains(Tensor(DType::kInt32, {}, std::vector<int32_t>{3})));
  EXPECT_FALSE(space.Contains(Tensor::Scalar(int64_t{6})));
  EXPECT_FALSE(space.Contains(Tensor::Scalar(int64_t{-1})));
  EXPECT_FALSE(space.Contains(Tensor::Scalar(2.0)));
  EXPECT_FALSE(space.Contains(Tensor::Vector(std::vector<int64_t>{1})));
}

TEST(DiscreteSpaceTest, StartShiftsTheRange) {
  const Space space = Space::Discrete(3, -1);
  EXPECT_TRUE(space.Contains(Tensor::Scalar(int64_t{-1})));
  EXPECT_TRUE(space.Contains(Tensor::Scalar(int64_t{1})));
  EXPECT_FALSE(space.Contains(Tensor::Scalar(int64_t{2})));
  EXPECT_EQ(space.ToString(), "Discrete(3, start=-1)");
}

TEST(DiscreteSpaceTest, ErrorsNameTheProblemAndTheRange) {
  const absl::Status status = Space::Discrete(6).Validate(Tensor::Scalar(int64_t{7}), "action");
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(status.message()), HasSubstr("action 7 is outside Discrete(6)"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("[0, 5]"));
  const absl::Status dtype = Space::Discrete(6).Validate(Tensor::Scalar(1.0), "action");
  EXPECT_THAT(std::string(dtype.message()), HasSubstr("dtype float64"));
}

TEST(DiscreteSpaceTest, SamplesCoverTheRangeAndStayInside) {
  const Space space = Space::Discrete(4, 10);
  Rng rng(7);
  std::vector<int> counts(4, 0);
  for (int i = 0; i < 4000; ++i) {
    const Tensor x = space.Sample(rng);
    ASSERT_TRUE(space.Contains(x));
    ++counts[x.AsInt64(0) - 10];
  }
  for (int c : counts) EXPECT_NEAR(c, 1000, 120);
}

TEST(BoxSpaceTest, ContainsChecksShapeDtypeBoundsAndFiniteness) {
  const Space space = Space::Box(-1.0, 1.0, {2});
  EXPECT_TRUE(space.Contains(Tensor::Vector(std::vector<float>{0.5f, -1.0f})));
  EXPECT_TRUE(space.Contains(Tensor::Vector(std::vector<double>{1.0, 0.0})));
  EXPECT_FALSE(space.Contains(Tensor::Vector(std::vector<double>{1.5, 0.0})));
  EXPECT_FALSE(space.Contains(Tensor::Vector(std::vector<double>{0.0})));
  EXPECT_FALSE(space.Contains(Tensor::Vector(std::vector<int64_t>{0, 0})));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const absl::Status status =
      space.Validate(Tensor::Vector(std::vector<double>{0.0, nan}), "action");
  EXPECT_THAT(std::string(status.message()), HasSubstr("action[1] is NaN"));
  const double inf = std::numeric_limits<double>::infinity();
  const Space unbounded = Space::Box(-inf, inf, {1}, DType::kFloat64);
  EXPECT_FALSE(unbounded.Contains(Tensor::Vector(std::vector<double>{inf})));
}

TEST(BoxSpaceTest, AValueJustOutsideIsShownExactly) {
  const Space space = Space::Box(-1.0, 1.0, {1}, DType::kFloat64);
  const absl::Status status =
      space.Validate(Tensor::Vector(std::vector<double>{1.0 + 1e-9}), "action");
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  // Six significant digits would say "= 1 is outside", naming no problem.
  EXPECT_THAT(std::string(status.message()), HasSubstr("action[0] = 1.000000001 is outside"));
  EXPECT_THAT(std::string(status.message()), HasSubstr("expected a value in [-1, 1]"));
}

TEST(BoxSpaceTest, Float32BoundsAreRoundedLikeGymnasium) {
  const Space space = Space::Box(-0.1, 0.1, {1});
  EXPECT_EQ(space.high()[0], static_cast<double>(0.1f));
  EXPECT_EQ(space.ToString(), absl::StrCat("Box(", static_cast<double>(-0.1f), ", ",
                                           static_cast<double>(0.1f), ", (1,), float32)"));
}

TEST(BoxSpaceTest, SamplesFollowTheBoundKinds) {
  const double inf = std::numeric_limits<double>::infinity();
  const Space space =
      Space::Box({-2.0, 0.0, -inf, -inf}, {2.0, inf, 5.0, inf}, {4}, DType::kFloat64);
  Rng rng(3);
  double sum_unbounded = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const Tensor x = space.Sample(rng);
    ASSERT_EQ(x.shape(), std::vector<int64_t>{4});
    EXPECT_GE(x.AsDouble(0), -2.0);
    EXPECT_LT(x.AsDouble(0), 2.0);
    EXPECT_GE(x.AsDouble(1), 0.0);
    EXPECT_LE(x.AsDouble(2), 5.0);
    sum_unbounded += x.AsDouble(3);
  }
  EXPECT_NEAR(sum_unbounded / 2000, 0.0, 0.1);
}

TEST(MultiDiscreteSpaceTest, ChecksEachElement) {
  const Space space = Space::MultiDiscrete({3, 2});
  EXPECT_TRUE(space.Contains(Tensor::Vector(std::vector<int64_t>{2, 1})));
  EXPECT_FALSE(space.Contains(Tensor::Vector(std::vector<int64_t>{2, 2})));
  EXPECT_FALSE(space.Contains(Tensor::Vector(std::vector<int64_t>{1})));
  EXPECT_EQ(space.ToString(), "MultiDiscrete([3 2])");
  Rng rng(1);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(space.Contains(space.Sample(rng)));
}

TEST(BatchSpaceTest, DiscreteBatchesIntoMultiDiscreteKeepingTheStart) {
  const absl::StatusOr<Space> batched = BatchSpace(Space::Discrete(6, -1), 3);
  ASSERT_TRUE(batched.ok()) << batched.status();
  EXPECT_EQ(*batched, Space::MultiDiscrete({6, 6, 6}, {-1, -1, -1}));
  EXPECT_TRUE(batched->Contains(Tensor::Vector(std::vector<int64_t>{-1, 4, 0})));
  EXPECT_FALSE(batched->Contains(Tensor::Vector(std::vector<int64_t>{-1, 5, 0})));
}

TEST(BatchSpaceTest, BoxGetsALeadingDimensionWithTheBoundsRepeated) {
  const Space single = Space::Box({-1.0, 0.0}, {1.0, 0.1}, {2}, DType::kFloat32);
  const absl::StatusOr<Space> batched = BatchSpace(single, 3);
  ASSERT_TRUE(batched.ok()) << batched.status();
  EXPECT_EQ(batched->shape(), (std::vector<int64_t>{3, 2}));
  EXPECT_EQ(batched->dtype(), DType::kFloat32);
  EXPECT_EQ(batched->low(), (std::vector<double>{-1, 0, -1, 0, -1, 0}));
  // The float32-rounded bound, repeated exactly.
  EXPECT_EQ(batched->high()[5], single.high()[1]);
  EXPECT_TRUE(batched->Contains(Tensor(DType::kFloat32, {3, 2}, std::vector<float>(6, 0.05f))));
  EXPECT_FALSE(batched->Contains(Tensor(DType::kFloat32, {2, 3}, std::vector<float>(6, 0.05f))));
}

TEST(BatchSpaceTest, RefusesMultiDiscreteAndEmptyBatches) {
  EXPECT_EQ(BatchSpace(Space::MultiDiscrete({3, 2}), 2).status().code(),
            absl::StatusCode::kUnimplemented);
  EXPECT_EQ(BatchSpace(Space::Discrete(2), 0).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gymrpc
