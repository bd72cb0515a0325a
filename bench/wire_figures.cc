#include "bench/wire_figures.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "bench/remote_step_probe.h"
#include "common/status_macros.h"

namespace gymrpc::bench {
namespace {

Figure TimeFigure(std::string name, InterleavedSamples samples, std::string baseline,
                  std::optional<double> target_ratio_p50) {
  const int64_t count = static_cast<int64_t>(samples.subject_us.size());
  return Figure{
      .name = std::move(name),
      .unit = "us",
      .value = ComputePercentiles(std::move(samples.subject_us)),
      .baseline = std::move(baseline),
      .baseline_value = ComputePercentiles(std::move(samples.baseline_us)),
      .samples = count,
      .target_ratio_p50 = target_ratio_p50,
  };
}

// `kind` Step (named "<kind>_step/<env_id>") against a raw round trip of its messages' sizes.
absl::StatusOr<Figure> StepAgainstRoundTrip(const WireBench& bench, const std::string& env_id,
                                            const std::string& kind,
                                            const client::MakeOptions& options,
                                            double target_ratio_p50) {
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> step,
                   RemoteStepProbe::Make(bench.server_target, env_id, options));
  const size_t out = step->request_bytes();
  const size_t back = step->response_bytes();
  const Probe round_trip{.run = [&] { return bench.ping_pong->RoundTrip(out, back); }};
  ASSIGN_OR_RETURN(InterleavedSamples samples,
                   MeasureInterleaved(step->probe(), round_trip, bench.options));
  RETURN_IF_ERROR(step->Close());
  return TimeFigure(
      absl::StrCat(kind, "_step/", env_id), std::move(samples),
      absl::StrCat("raw TCP round trip on loopback, ", out, " B out, ", back, " B back"),
      target_ratio_p50);
}

}  // namespace

absl::StatusOr<Figure> UnaryStepFigure(const WireBench& bench, const std::string& env_id) {
  return StepAgainstRoundTrip(bench, env_id, "unary", {.streaming = false}, 2.0);
}

absl::StatusOr<Figure> StreamingStepFigure(const WireBench& bench, const std::string& env_id) {
  return StepAgainstRoundTrip(bench, env_id, "streaming", {.streaming = true}, 1.3);
}

absl::StatusOr<Figure> StreamingVsUnaryStepFigure(const WireBench& bench,
                                                  const std::string& env_id) {
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> streaming,
                   RemoteStepProbe::Make(bench.server_target, env_id, {.streaming = true}));
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> unary,
                   RemoteStepProbe::Make(bench.server_target, env_id, {.streaming = false}));
  ASSIGN_OR_RETURN(InterleavedSamples samples,
                   MeasureInterleaved(streaming->probe(), unary->probe(), bench.options));
  RETURN_IF_ERROR(streaming->Close());
  RETURN_IF_ERROR(unary->Close());
  return TimeFigure(absl::StrCat("streaming_vs_unary_step/", env_id), std::move(samples),
                    "unary Step through RemoteEnv, same environment and actions", std::nullopt);
}

}  // namespace gymrpc::bench
