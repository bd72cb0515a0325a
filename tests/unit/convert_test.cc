#include "wire/convert.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gymrpc::wire {
namespace {

using ::testing::HasSubstr;

Tensor RoundTrip(const Tensor& t) {
  v1::Tensor proto;
  TensorToProto(t, &proto);
  absl::StatusOr<Tensor> back = TensorFromProto(proto, "x");
  EXPECT_TRUE(back.ok()) << back.status();
  return *back;
}

TEST(ConvertTest, TensorsOfEveryDtypeRoundTrip) {
  const std::vector<Tensor> tensors = {
      Tensor::Scalar(int64_t{-3}),
      Tensor::Scalar(2.5),
      Tensor::Vector(std::vector<float>{1.5f, -2.0f}),
      Tensor(DType::kInt32, {2, 1}, std::vector<int32_t>{7, 8}),
      Tensor(DType::kUint8, {1, 2, 3}, std::vector<uint8_t>{0, 1, 2, 253, 254, 255}),
      Tensor(DType::kBool, {3}, std::vector<uint8_t>{1, 0, 1}),
      Tensor(DType::kFloat64, {0}, std::vector<double>{}),
  };
  for (const Tensor& t : tensors) EXPECT_EQ(RoundTrip(t), t) << t.DebugString();
}

TEST(ConvertTest, MalformedTensorsAreRefusedWithAReason) {
  v1::Tensor proto;
  EXPECT_THAT(std::string(TensorFromProto(proto, "action").status().message()),
              HasSubstr("action has no dtype"));
  proto.set_dtype(v1::DTYPE_INT64);
  proto.add_shape(2);
  proto.add_int64_values(1);
  EXPECT_THAT(std::string(TensorFromProto(proto, "action").status().message()),
              HasSubstr("shape (2,) (2 values) but carries 1 values"));
  proto.add_int64_values(2);
  proto.add_float64_values(1.0);
  EXPECT_THAT(std::string(TensorFromProto(proto, "action").status().message()),
              HasSubstr("another dtype's field"));
  proto.clear_float64_values();
  proto.add_shape(-1);
  EXPECT_THAT(std::string(TensorFromProto(proto, "action").status().message()),
              HasSubstr("negative dimension"));
  proto.clear_shape();
  for (int i = 0; i < 4; ++i) proto.add_shape(int64_t{1} << 20);
  EXPECT_THAT(std::string(TensorFromProto(proto, "action").status().message()),
              HasSubstr("far too large"));
  proto.set_dtype(static_cast<v1::DType>(99));
  EXPECT_EQ(TensorFromProto(proto, "action").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(ConvertTest, SpacesRoundTrip) {
  for (const Space& space :
       {Space::Discrete(500), Space::Discrete(3, -1),
        Space::Box(-1.0, 2.0, {2, 2}, DType::kFloat64), Space::MultiDiscrete({3, 4}, {0, 1})}) {
    v1::Space proto;
    SpaceToProto(space, &proto);
    absl::StatusOr<Space> back = SpaceFromProto(proto);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(*back, space) << space.ToString();
  }
  EXPECT_FALSE(SpaceFromProto(v1::Space()).ok());
}

TEST(ConvertTest, StructsRoundTripWithNesting) {
  const Struct value = {{"prob", 1.0},
                        {"action_mask", List{1, 0, 1}},
                        {"nested", Struct{{"ok", true}, {"name", "taxi"}, {"none", Value()}}}};
  google::protobuf::Struct proto;
  StructToProto(value, &proto);
  EXPECT_EQ(StructFromProto(proto), value);
}

TEST(ConvertTest, TransitionModelsRoundTripAndOutOfRangeStatesAreRefused) {
  TransitionModel model(2, 2);
  model.mutable_outcomes(0, 1) = {{0.75, 1, 1.0, true}, {0.25, 0, 0.0, false}};
  model.mutable_outcomes(1, 0) = {{1.0, 1, 0.0, true}};
  v1::GetTransitionModelResponse proto;
  TransitionModelToProto(model, &proto);
  EXPECT_EQ(proto.transitions_size(), 3);
  absl::StatusOr<TransitionModel> back = TransitionModelFromProto(proto);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->outcomes(0, 1), model.outcomes(0, 1));
  EXPECT_EQ(back->outcomes(1, 0), model.outcomes(1, 0));
  EXPECT_TRUE(back->outcomes(0, 0).empty());
  proto.mutable_transitions(0)->set_next_state(2);
  EXPECT_FALSE(TransitionModelFromProto(proto).ok());
}

TEST(ConvertTest, StatusCodesAndMessagesSurviveBothWays) {
  const absl::Status status = absl::FailedPreconditionError("call Reset first");
  const grpc::Status grpc_status = ToGrpcStatus(status);
  EXPECT_EQ(grpc_status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(grpc_status.error_message(), "call Reset first");
  EXPECT_EQ(FromGrpcStatus(grpc_status), status);
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  EXPECT_EQ(FromGrpcStatus(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, "full")).code(),
            absl::StatusCode::kResourceExhausted);
}

}  // namespace
}  // namespace gymrpc::wire
