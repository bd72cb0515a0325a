#include "bench/metrics_figures.h"

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "bench/latency_figure.h"
#include "bench/remote_step_probe.h"
#include "client_cpp/remote_vector_env.h"
#include "common/rng.h"
#include "common/status_macros.h"

namespace gymrpc::bench {
namespace {

constexpr double kTargetRatioP50 = 1.05;
constexpr uint64_t kSeed = 42;
// Action batches drawn beforehand and used in turn (sampling is not timed).
constexpr int kActionBatches = 64;

// Vector steps of one RemoteVectorEnv, as a Probe.
class VectorStepProbe {
 public:
  static absl::StatusOr<std::unique_ptr<VectorStepProbe>> Make(const std::string& target,
                                                               const std::string& env_id,
                                                               int num_envs) {
    auto channel = grpc::CreateChannel(target, grpc::InsecureChannelCredentials());
    ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteVectorEnv> env,
                     client::RemoteVectorEnv::Make(channel, env_id, num_envs));
    Rng rng(kSeed);
    std::vector<Tensor> actions;
    for (int i = 0; i < kActionBatches; ++i) actions.push_back(env->action_space().Sample(rng));
    RETURN_IF_ERROR(env->Reset(kSeed).status());
    return std::unique_ptr<VectorStepProbe>(
        new VectorStepProbe(std::move(env), std::move(actions)));
  }

  // Autoreset next-step: ended copies reset inside Step, so there is nothing to prepare.
  Probe probe() {
    return Probe{.run = [this]() -> absl::Status {
      RETURN_IF_ERROR(env_->Step(actions_[next_]).status());
      next_ = (next_ + 1) % actions_.size();
      return absl::OkStatus();
    }};
  }

  absl::Status Close() { return env_->Close(); }

 private:
  VectorStepProbe(std::unique_ptr<client::RemoteVectorEnv> env, std::vector<Tensor> actions)
      : env_(std::move(env)), actions_(std::move(actions)) {}

  std::unique_ptr<client::RemoteVectorEnv> env_;
  std::vector<Tensor> actions_;
  size_t next_ = 0;
};

}  // namespace

absl::StatusOr<Figure> StreamingStepMetricsFigure(const MetricsBench& bench,
                                                  const std::string& env_id) {
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> on,
                   RemoteStepProbe::Make(bench.metrics_on_target, env_id, {.streaming = true}));
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> off,
                   RemoteStepProbe::Make(bench.metrics_off_target, env_id, {.streaming = true}));
  ASSIGN_OR_RETURN(InterleavedSamples samples,
                   MeasureInterleaved(on->probe(), off->probe(), bench.options));
  RETURN_IF_ERROR(on->Close());
  RETURN_IF_ERROR(off->Close());
  return LatencyFigure(absl::StrCat("streaming_step_metrics_on_vs_off/", env_id),
                       std::move(samples),
                       "the same streaming Step on a server without --metrics_address, same "
                       "actions, same run",
                       kTargetRatioP50);
}

absl::StatusOr<Figure> VectorStepMetricsFigure(const MetricsBench& bench, const std::string& env_id,
                                               int num_envs, const InterleaveOptions& options) {
  ASSIGN_OR_RETURN(std::unique_ptr<VectorStepProbe> on,
                   VectorStepProbe::Make(bench.metrics_on_target, env_id, num_envs));
  ASSIGN_OR_RETURN(std::unique_ptr<VectorStepProbe> off,
                   VectorStepProbe::Make(bench.metrics_off_target, env_id, num_envs));
  ASSIGN_OR_RETURN(InterleavedSamples samples,
                   MeasureInterleaved(on->probe(), off->probe(), options));
  RETURN_IF_ERROR(on->Close());
  RETURN_IF_ERROR(off->Close());
  return LatencyFigure(absl::StrCat("vector_step_metrics_on_vs_off/", env_id, "_x", num_envs),
                       std::move(samples),
                       absl::StrCat("the same unary VectorStep of ", num_envs,
                                    " copies on a server without --metrics_address, same "
                                    "actions, same run"),
                       kTargetRatioP50);
}

}  // namespace gymrpc::bench
