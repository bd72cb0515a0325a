#include "wire/results_convert.h"

#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "wire/convert.h"
#include "wire/packed_infos.h"

namespace gymrpc::wire {
namespace {

template <typename VectorResponse>
void InfosToProto(const std::vector<Struct>& infos, bool pack_infos, VectorResponse* proto) {
  if (pack_infos) {
    PackInfos(infos, proto->mutable_packed_infos(), proto->mutable_infos());
    return;
  }
  for (const Struct& info : infos) StructToProto(info, proto->add_infos());
}

}  // namespace

v1::AutoresetMode AutoresetModeToProto(AutoresetMode mode) {
  switch (mode) {
    case AutoresetMode::kNextStep:
      return v1::AUTORESET_MODE_NEXT_STEP;
    case AutoresetMode::kSameStep:
      return v1::AUTORESET_MODE_SAME_STEP;
    case AutoresetMode::kDisabled:
      return v1::AUTORESET_MODE_DISABLED;
  }
  return v1::AUTORESET_MODE_UNSPECIFIED;
}

absl::StatusOr<AutoresetMode> AutoresetModeFromProto(v1::AutoresetMode mode) {
  switch (mode) {
    case v1::AUTORESET_MODE_UNSPECIFIED:
    case v1::AUTORESET_MODE_NEXT_STEP:
      return AutoresetMode::kNextStep;
    case v1::AUTORESET_MODE_SAME_STEP:
      return AutoresetMode::kSameStep;
    case v1::AUTORESET_MODE_DISABLED:
      return AutoresetMode::kDisabled;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("autoreset_mode ", static_cast<int>(mode),
                       " is not an AutoresetMode (NEXT_STEP, SAME_STEP or DISABLED)"));
  }
}

void ResetResultToProto(const ResetResult& result, v1::ResetResponse* proto) {
  TensorToProto(result.observation, proto->mutable_observation());
  StructToProto(result.info, proto->mutable_info());
}

absl::StatusOr<ResetResult> ResetResultFromProto(const v1::ResetResponse& proto) {
  ASSIGN_OR_RETURN(Tensor observation, TensorFromProto(proto.observation(), "observation"));
  return ResetResult{std::move(observation), StructFromProto(proto.info())};
}

void StepResultToProto(const StepResult& result, v1::StepResponse* proto) {
  TensorToProto(result.observation, proto->mutable_observation());
  proto->set_reward(result.reward);
  proto->set_terminated(result.terminated);
  proto->set_truncated(result.truncated);
  StructToProto(result.info, proto->mutable_info());
}

absl::StatusOr<StepResult> StepResultFromProto(const v1::StepResponse& proto) {
  ASSIGN_OR_RETURN(Tensor observation, TensorFromProto(proto.observation(), "observation"));
  return StepResult{std::move(observation), proto.reward(), proto.terminated(), proto.truncated(),
                    StructFromProto(proto.info())};
}

void RenderFrameToProto(RenderFrame frame, v1::RenderResponse* proto) {
  if (auto* text = std::get_if<std::string>(&frame)) {
    proto->set_ansi(std::move(*text));
  } else {
    TensorToProto(std::get<Tensor>(frame), proto->mutable_rgb_array());
  }
}

absl::StatusOr<RenderFrame> RenderFrameFromProto(v1::RenderResponse proto) {
  if (proto.has_rgb_array()) {
    ASSIGN_OR_RETURN(Tensor image, TensorFromProto(proto.rgb_array(), "rgb_array"));
    return RenderFrame(std::move(image));
  }
  return RenderFrame(std::move(*proto.mutable_ansi()));
}

void VectorResetResultToProto(const VectorResetResult& result, bool pack_infos,
                              v1::VectorResetResponse* proto) {
  TensorToProto(result.observations, proto->mutable_observations());
  InfosToProto(result.infos, pack_infos, proto);
}

absl::StatusOr<VectorResetResult> VectorResetResultFromProto(const v1::VectorResetResponse& proto,
                                                             int num_envs) {
  ASSIGN_OR_RETURN(Tensor observations, TensorFromProto(proto.observations(), "observations"));
  ASSIGN_OR_RETURN(std::vector<Struct> infos,
                   UnpackInfos(proto.packed_infos(), proto.infos(), num_envs));
  return VectorResetResult{std::move(observations), std::move(infos)};
}

void VectorStepResultToProto(const VectorStepResult& result, bool pack_infos,
                             v1::VectorStepResponse* proto) {
  TensorToProto(result.observations, proto->mutable_observations());
  proto->mutable_rewards()->Add(result.rewards.begin(), result.rewards.end());
  proto->mutable_terminations()->Add(result.terminated.begin(), result.terminated.end());
  proto->mutable_truncations()->Add(result.truncated.begin(), result.truncated.end());
  InfosToProto(result.infos, pack_infos, proto);
}

absl::StatusOr<VectorStepResult> VectorStepResultFromProto(const v1::VectorStepResponse& proto,
                                                           int num_envs) {
  ASSIGN_OR_RETURN(Tensor observations, TensorFromProto(proto.observations(), "observations"));
  ASSIGN_OR_RETURN(std::vector<Struct> infos,
                   UnpackInfos(proto.packed_infos(), proto.infos(), num_envs));
  VectorStepResult result{std::move(observations),
                          {proto.rewards().begin(), proto.rewards().end()},
                          {proto.terminations().begin(), proto.terminations().end()},
                          {proto.truncations().begin(), proto.truncations().end()},
                          std::move(infos)};
  const auto n = static_cast<size_t>(num_envs);
  if (result.rewards.size() != n || result.terminated.size() != n || result.truncated.size() != n ||
      result.infos.size() != n) {
    return absl::DataLossError(absl::StrCat("the server answered a step of ", num_envs,
                                            " copies with another number of results"));
  }
  return result;
}

}  // namespace gymrpc::wire
