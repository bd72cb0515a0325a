// What reset, step and render return (common/gym_types.h), for one environment and for a
// vector environment, as their answers carry it; and the autoreset mode, which decides what a
// vector step returns after a copy's episode ended. The server writes the answers, the client
// reads them back; a reader refuses what no server sends, so callers can trust the result.
#ifndef GYMRPC_WIRE_RESULTS_CONVERT_H_
#define GYMRPC_WIRE_RESULTS_CONVERT_H_

#include "absl/status/statusor.h"
#include "common/gym_types.h"
#include "gymrpc/v1/env_service.pb.h"

namespace gymrpc::wire {

v1::AutoresetMode AutoresetModeToProto(AutoresetMode mode);
// AUTORESET_MODE_UNSPECIFIED is NEXT_STEP, Gymnasium's default; InvalidArgument for a number
// that is no AutoresetMode.
absl::StatusOr<AutoresetMode> AutoresetModeFromProto(v1::AutoresetMode mode);

void ResetResultToProto(const ResetResult& result, v1::ResetResponse* proto);
// InvalidArgument for an observation that is no valid tensor.
absl::StatusOr<ResetResult> ResetResultFromProto(const v1::ResetResponse& proto);

void StepResultToProto(const StepResult& result, v1::StepResponse* proto);
absl::StatusOr<StepResult> StepResultFromProto(const v1::StepResponse& proto);

// Taken by value: the text of an ansi frame moves into (and out of) the message.
void RenderFrameToProto(RenderFrame frame, v1::RenderResponse* proto);
// An answer with neither member set is empty text, as an ansi frame of nothing.
absl::StatusOr<RenderFrame> RenderFrameFromProto(v1::RenderResponse proto);

// The infos packed per key (wire/packed_infos.h) when the client asked at Make
// (MakeRequest.pack_infos); otherwise one Struct per copy, as clients that predate packing read.
void VectorResetResultToProto(const VectorResetResult& result, bool pack_infos,
                              v1::VectorResetResponse* proto);
// Reads packed and per-copy infos alike (UnpackInfos), for `num_envs` copies.
absl::StatusOr<VectorResetResult> VectorResetResultFromProto(const v1::VectorResetResponse& proto,
                                                             int num_envs);

void VectorStepResultToProto(const VectorStepResult& result, bool pack_infos,
                             v1::VectorStepResponse* proto);
// DataLoss when the answer does not carry one reward, termination, truncation and info for
// each of the `num_envs` copies.
absl::StatusOr<VectorStepResult> VectorStepResultFromProto(const v1::VectorStepResponse& proto,
                                                           int num_envs);

}  // namespace gymrpc::wire

#endif  // GYMRPC_WIRE_RESULTS_CONVERT_H_
