#include "wire/convert.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <variant>
#include <vector>

#include "common/env_spec.h"
#include "common/gym_types.h"
#include "wire/results_convert.h"
#include "wire/spec_convert.h"

namespace gymrpc::wire {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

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

TEST(ConvertTest, SessionErrorsKeepCodeAndMessageAndNeverReadAsOk) {
  const absl::Status status = absl::InvalidArgumentError("action 7 is outside Discrete(6)");
  v1::SessionError proto;
  StatusToProto(status, &proto);
  EXPECT_EQ(proto.code(), 3);  // google.rpc.Code INVALID_ARGUMENT
  EXPECT_EQ(proto.message(), "action 7 is outside Discrete(6)");
  EXPECT_EQ(StatusFromProto(proto), status);
  proto.set_code(0);
  const absl::Status ok_code = StatusFromProto(proto);
  EXPECT_EQ(ok_code.code(), absl::StatusCode::kUnknown);
  EXPECT_THAT(std::string(ok_code.message()), HasSubstr("outside Discrete(6)"));
}

// A spec made by hand: every field set, including kwargs and reset options of several types
// (the registry's environments may publish no reset options).
EnvSpec HandMadeSpec() {
  EnvSpec spec;
  spec.id = "Toy-v2";
  spec.description = "A toy.";
  spec.max_episode_steps = 100;
  spec.reward_threshold = 9.5;
  spec.render_modes = {"ansi", "rgb_array"};
  spec.render_fps = 12.5;
  spec.kwargs = {
      {.name = "mode",
       .type = KwargType::kString,
       .default_value = Value("pid"),
       .description = "who pushes",
       .choices = {"pid", "agent"}},
      {.name = "slip",
       .type = KwargType::kDoubleList,
       .default_value = Value(List{1.0, 0.0}),
       .description = "slip probabilities",
       .min = 0.0,
       .max = 1.0,
       .max_items = 2},
  };
  spec.reset_options = {
      {.name = "low",
       .type = KwargType::kDouble,
       .default_value = Value(-0.05),
       .description = "lowest start",
       .min = -1.0},
      {.name = "start",
       .type = KwargType::kInt,
       .default_value = Value(),
       .description = "the start state; null: drawn"},
      {.name = "fixed",
       .type = KwargType::kBool,
       .default_value = Value(false),
       .description = "no noise"},
      {.name = "cells",
       .type = KwargType::kStringList,
       .default_value = Value(List{"a"}),
       .description = "cells",
       .max_items = 10,
       .max_string_bytes = 3},
  };
  return spec;
}

void ExpectKwargSpec(const v1::KwargSpec& proto, const KwargSpec& kwarg, v1::KwargType type) {
  EXPECT_EQ(proto.name(), kwarg.name);
  EXPECT_EQ(proto.type(), type) << kwarg.name;
  EXPECT_EQ(ValueFromProto(proto.default_value()), kwarg.default_value) << kwarg.name;
  EXPECT_EQ(proto.description(), kwarg.description);
  EXPECT_EQ(std::vector<std::string>(proto.choices().begin(), proto.choices().end()),
            kwarg.choices);
  EXPECT_EQ(proto.has_min() ? std::optional<double>(proto.min()) : std::nullopt, kwarg.min);
  EXPECT_EQ(proto.has_max() ? std::optional<double>(proto.max()) : std::nullopt, kwarg.max);
  EXPECT_EQ(proto.has_max_items() ? std::optional<int64_t>(proto.max_items()) : std::nullopt,
            kwarg.max_items);
  EXPECT_EQ(proto.has_max_string_bytes() ? std::optional<int64_t>(proto.max_string_bytes())
                                         : std::nullopt,
            kwarg.max_string_bytes);
}

TEST(ConvertTest, SpecsCarryEveryFieldWithKwargsAndResetOptions) {
  const EnvSpec spec = HandMadeSpec();
  v1::EnvSpec proto;
  EnvSpecToProto(spec, Space::Discrete(16), Space::Box(-1.0, 1.0, {2}, DType::kFloat32),
                 /*has_transition_model=*/true, /*max_episode_steps=*/50, &proto);
  EXPECT_EQ(proto.id(), "Toy-v2");
  EXPECT_EQ(proto.description(), "A toy.");
  EXPECT_EQ(*SpaceFromProto(proto.observation_space()), Space::Discrete(16));
  EXPECT_EQ(*SpaceFromProto(proto.action_space()), Space::Box(-1.0, 1.0, {2}, DType::kFloat32));
  // The time limit is the one the environment was made with, not the entry's.
  ASSERT_TRUE(proto.has_max_episode_steps());
  EXPECT_EQ(proto.max_episode_steps(), 50);
  ASSERT_TRUE(proto.has_reward_threshold());
  EXPECT_EQ(proto.reward_threshold(), 9.5);
  EXPECT_THAT(proto.render_modes(), ElementsAre("ansi", "rgb_array"));
  ASSERT_TRUE(proto.has_render_fps());
  EXPECT_EQ(proto.render_fps(), 12.5);
  EXPECT_TRUE(proto.has_transition_model());
  ASSERT_EQ(proto.kwargs_size(), 2);
  ExpectKwargSpec(proto.kwargs(0), spec.kwargs[0], v1::KWARG_TYPE_STRING);
  ExpectKwargSpec(proto.kwargs(1), spec.kwargs[1], v1::KWARG_TYPE_DOUBLE_LIST);
  ASSERT_EQ(proto.reset_options_size(), 4);
  ExpectKwargSpec(proto.reset_options(0), spec.reset_options[0], v1::KWARG_TYPE_DOUBLE);
  ExpectKwargSpec(proto.reset_options(1), spec.reset_options[1], v1::KWARG_TYPE_INT);
  EXPECT_TRUE(proto.reset_options(1).default_value().has_null_value());
  ExpectKwargSpec(proto.reset_options(2), spec.reset_options[2], v1::KWARG_TYPE_BOOL);
  ExpectKwargSpec(proto.reset_options(3), spec.reset_options[3], v1::KWARG_TYPE_STRING_LIST);
}

TEST(ConvertTest, SpecsWithoutLimitsOrOptionsLeaveThemUnset) {
  EnvSpec spec;
  spec.id = "Bare-v0";
  v1::EnvSpec proto;
  proto.add_reset_options()->set_name("stale");  // what was there before is replaced
  EnvSpecToProto(spec, Space::Discrete(2), Space::Discrete(2), /*has_transition_model=*/false,
                 std::nullopt, &proto);
  EXPECT_FALSE(proto.has_max_episode_steps());
  EXPECT_FALSE(proto.has_reward_threshold());
  EXPECT_FALSE(proto.has_render_fps());
  EXPECT_FALSE(proto.has_transition_model());
  EXPECT_THAT(proto.kwargs(), IsEmpty());
  EXPECT_THAT(proto.reset_options(), IsEmpty());
}

TEST(ConvertTest, AutoresetModesRoundTripAndUnknownNumbersAreRefused) {
  for (AutoresetMode mode :
       {AutoresetMode::kNextStep, AutoresetMode::kSameStep, AutoresetMode::kDisabled}) {
    absl::StatusOr<AutoresetMode> back = AutoresetModeFromProto(AutoresetModeToProto(mode));
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(*back, mode);
  }
  EXPECT_EQ(*AutoresetModeFromProto(v1::AUTORESET_MODE_UNSPECIFIED), AutoresetMode::kNextStep);
  const absl::Status unknown = AutoresetModeFromProto(static_cast<v1::AutoresetMode>(7)).status();
  EXPECT_EQ(unknown.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(unknown.message()), HasSubstr("autoreset_mode 7"));
}

TEST(ConvertTest, ResetAndStepResultsRoundTrip) {
  const ResetResult reset{Tensor::Scalar(int64_t{42}), {{"prob", 1.0}}};
  v1::ResetResponse reset_proto;
  ResetResultToProto(reset, &reset_proto);
  absl::StatusOr<ResetResult> reset_back = ResetResultFromProto(reset_proto);
  ASSERT_TRUE(reset_back.ok()) << reset_back.status();
  EXPECT_EQ(reset_back->observation, reset.observation);
  EXPECT_EQ(reset_back->info, reset.info);

  const StepResult step{Tensor::Vector(std::vector<float>{0.5f, -1.0f}),
                        -1.5,
                        true,
                        false,
                        {{"action_mask", List{1, 0}}}};
  v1::StepResponse step_proto;
  StepResultToProto(step, &step_proto);
  EXPECT_TRUE(step_proto.terminated());
  EXPECT_FALSE(step_proto.truncated());
  absl::StatusOr<StepResult> step_back = StepResultFromProto(step_proto);
  ASSERT_TRUE(step_back.ok()) << step_back.status();
  EXPECT_EQ(step_back->observation, step.observation);
  EXPECT_EQ(step_back->reward, -1.5);
  EXPECT_EQ(std::pair(step_back->terminated, step_back->truncated), std::pair(true, false));
  EXPECT_EQ(step_back->info, step.info);

  step_proto.clear_observation();
  EXPECT_THAT(std::string(StepResultFromProto(step_proto).status().message()),
              HasSubstr("observation has no dtype"));
}

TEST(ConvertTest, RenderFramesRoundTripAsTextOrImage) {
  v1::RenderResponse text;
  RenderFrameToProto(RenderFrame(std::string("+---+\n|R: |")), &text);
  EXPECT_EQ(text.ansi(), "+---+\n|R: |");
  absl::StatusOr<RenderFrame> text_back = RenderFrameFromProto(text);
  ASSERT_TRUE(text_back.ok()) << text_back.status();
  EXPECT_EQ(std::get<std::string>(*text_back), "+---+\n|R: |");

  const Tensor image(DType::kUint8, {1, 2, 3}, std::vector<uint8_t>{1, 2, 3, 4, 5, 6});
  v1::RenderResponse rgb;
  RenderFrameToProto(RenderFrame(image), &rgb);
  ASSERT_TRUE(rgb.has_rgb_array());
  absl::StatusOr<RenderFrame> image_back = RenderFrameFromProto(rgb);
  ASSERT_TRUE(image_back.ok()) << image_back.status();
  EXPECT_EQ(std::get<Tensor>(*image_back), image);

  absl::StatusOr<RenderFrame> empty = RenderFrameFromProto(v1::RenderResponse());
  ASSERT_TRUE(empty.ok()) << empty.status();
  EXPECT_EQ(std::get<std::string>(*empty), "");
}

VectorStepResult ThreeCopiesStep() {
  return VectorStepResult{Tensor(DType::kInt64, {3}, std::vector<int64_t>{4, 5, 6}),
                          {1.0, -1.0, 0.5},
                          {true, false, false},
                          {false, false, true},
                          {{{"prob", 1.0}}, {}, {{"prob", 0.5}, {"label", "x"}}}};
}

TEST(ConvertTest, VectorResultsRoundTripPackedOrPerCopy) {
  const VectorStepResult step = ThreeCopiesStep();
  for (bool pack_infos : {false, true}) {
    SCOPED_TRACE(pack_infos ? "packed" : "per copy");
    v1::VectorStepResponse proto;
    VectorStepResultToProto(step, pack_infos, &proto);
    EXPECT_THAT(proto.rewards(), ElementsAre(1.0, -1.0, 0.5));
    EXPECT_THAT(proto.terminations(), ElementsAre(true, false, false));
    EXPECT_THAT(proto.truncations(), ElementsAre(false, false, true));
    EXPECT_EQ(proto.packed_infos_size(), pack_infos ? 1 : 0);  // "prob" packs, "label" does not
    absl::StatusOr<VectorStepResult> back = VectorStepResultFromProto(proto, 3);
    ASSERT_TRUE(back.ok()) << back.status();
    EXPECT_EQ(back->observations, step.observations);
    EXPECT_EQ(back->rewards, step.rewards);
    EXPECT_EQ(back->terminated, step.terminated);
    EXPECT_EQ(back->truncated, step.truncated);
    EXPECT_EQ(back->infos, step.infos);

    const VectorResetResult reset{step.observations, step.infos};
    v1::VectorResetResponse reset_proto;
    VectorResetResultToProto(reset, pack_infos, &reset_proto);
    absl::StatusOr<VectorResetResult> reset_back = VectorResetResultFromProto(reset_proto, 3);
    ASSERT_TRUE(reset_back.ok()) << reset_back.status();
    EXPECT_EQ(reset_back->observations, reset.observations);
    EXPECT_EQ(reset_back->infos, reset.infos);
  }
}

TEST(ConvertTest, VectorStepAnswersOfAnotherCopyCountAreRefused) {
  v1::VectorStepResponse proto;
  VectorStepResultToProto(ThreeCopiesStep(), /*pack_infos=*/false, &proto);
  EXPECT_EQ(VectorStepResultFromProto(proto, 3).status(), absl::OkStatus());
  for (auto drop : {+[](v1::VectorStepResponse& p) { p.mutable_rewards()->RemoveLast(); },
                    +[](v1::VectorStepResponse& p) { p.mutable_terminations()->RemoveLast(); },
                    +[](v1::VectorStepResponse& p) { p.mutable_truncations()->RemoveLast(); }}) {
    v1::VectorStepResponse short_one = proto;
    drop(short_one);
    const absl::Status status = VectorStepResultFromProto(short_one, 3).status();
    EXPECT_EQ(status.code(), absl::StatusCode::kDataLoss);
    EXPECT_THAT(std::string(status.message()), HasSubstr("step of 3 copies"));
  }
  // Per-copy infos of another count are refused by UnpackInfos.
  proto.mutable_infos()->RemoveLast();
  EXPECT_EQ(VectorStepResultFromProto(proto, 3).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace gymrpc::wire
