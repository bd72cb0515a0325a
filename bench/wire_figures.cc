#include "bench/wire_figures.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client_cpp/remote_env.h"
#include "common/rng.h"
#include "common/status_macros.h"
#include "gymrpc/v1/env_service.pb.h"
#include "wire/convert.h"

namespace gymrpc::bench {
namespace {

constexpr uint64_t kSeed = 42;
// Actions are drawn before timing and used in turn, so sampling is not timed.
constexpr size_t kNumActions = 4096;

// The StepRequest and StepResponse RemoteEnv::Step exchanges for `action` and `result`, as
// serialized protobuf (gRPC's own framing and headers come on top, on both sides).
struct StepMessageSizes {
  size_t request_bytes;
  size_t response_bytes;
};

StepMessageSizes MeasureStepMessages(const client::RemoteEnv& env, const Tensor& action,
                                     const StepResult& result) {
  v1::StepRequest request;
  request.set_handle(env.handle());
  wire::TensorToProto(action, request.mutable_action());
  v1::StepResponse response;
  wire::TensorToProto(result.observation, response.mutable_observation());
  response.set_reward(result.reward);
  response.set_terminated(result.terminated);
  response.set_truncated(result.truncated);
  wire::StructToProto(result.info, response.mutable_info());
  return {request.ByteSizeLong(), response.ByteSizeLong()};
}

}  // namespace

absl::StatusOr<Figure> UnaryStepFigure(const WireBench& bench, const std::string& env_id) {
  ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteEnv> env,
                   client::RemoteEnv::Make(bench.server_target, env_id));
  Rng rng(kSeed);
  std::vector<Tensor> actions;
  actions.reserve(kNumActions);
  for (size_t i = 0; i < kNumActions; ++i) actions.push_back(env->action_space().Sample(rng));

  RETURN_IF_ERROR(env->Reset(kSeed).status());
  ASSIGN_OR_RETURN(StepResult first, env->Step(actions[0]));
  const StepMessageSizes sizes = MeasureStepMessages(*env, actions[0], first);

  size_t next_action = 1;
  bool episode_over = first.terminated || first.truncated;
  const Probe step{
      .prepare = [&]() -> absl::Status {
        if (!episode_over) return absl::OkStatus();
        episode_over = false;
        return env->Reset().status();
      },
      .run = [&]() -> absl::Status {
        ASSIGN_OR_RETURN(StepResult result, env->Step(actions[next_action]));
        next_action = (next_action + 1) % kNumActions;
        episode_over = result.terminated || result.truncated;
        return absl::OkStatus();
      },
  };
  const Probe round_trip{
      .run = [&] { return bench.ping_pong->RoundTrip(sizes.request_bytes, sizes.response_bytes); },
  };
  ASSIGN_OR_RETURN(InterleavedSamples samples, MeasureInterleaved(step, round_trip, bench.options));
  RETURN_IF_ERROR(env->Close());

  const int64_t count = static_cast<int64_t>(samples.subject_us.size());
  return Figure{
      .name = absl::StrCat("unary_step/", env_id),
      .unit = "us",
      .value = ComputePercentiles(std::move(samples.subject_us)),
      .baseline = absl::StrCat("raw TCP round trip on loopback, ", sizes.request_bytes, " B out, ",
                               sizes.response_bytes, " B back"),
      .baseline_value = ComputePercentiles(std::move(samples.baseline_us)),
      .samples = count,
      .target_ratio_p50 = 2.0,
  };
}

}  // namespace gymrpc::bench
