#include "bench/echo_figures.h"

#include <cstddef>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "bench/grpc_echo_probe.h"
#include "bench/latency_figure.h"
#include "bench/remote_step_probe.h"
#include "common/status_macros.h"

namespace gymrpc::bench {
namespace {

// The target column of the figures that measure the floor itself.
constexpr char kFloorNote[] = "gRPC's floor";

// The serialized sizes of a real step's messages, as RemoteEnv sends them.
struct StepSizes {
  size_t out = 0;
  size_t back = 0;
};

absl::StatusOr<StepSizes> StepSizesOf(const WireBench& bench, const std::string& env_id,
                                      bool streaming) {
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> step,
                   RemoteStepProbe::Make(bench.server_target, env_id, {.streaming = streaming}));
  const StepSizes sizes{.out = step->request_bytes(), .back = step->response_bytes()};
  RETURN_IF_ERROR(step->Close());
  return sizes;
}

// The echo in `mode`, sized as `env_id`'s step, against a raw round trip of the same sizes.
absl::StatusOr<Figure> EchoAgainstRoundTrip(const WireBench& bench, const std::string& env_id,
                                            GrpcEchoProbe::Mode mode) {
  const bool streaming = mode == GrpcEchoProbe::Mode::kStream;
  ASSIGN_OR_RETURN(const StepSizes sizes, StepSizesOf(bench, env_id, streaming));
  ASSIGN_OR_RETURN(std::unique_ptr<GrpcEchoProbe> echo,
                   GrpcEchoProbe::Make(bench.echo_target, mode, sizes.out, sizes.back));
  const Probe round_trip{.run = [&] { return bench.ping_pong->RoundTrip(sizes.out, sizes.back); }};
  ASSIGN_OR_RETURN(InterleavedSamples samples,
                   MeasureInterleaved(echo->probe(), round_trip, bench.options));
  Figure figure =
      LatencyFigure(absl::StrCat(streaming ? "grpc_echo_stream/" : "grpc_echo_unary/", env_id),
                    std::move(samples),
                    absl::StrCat("raw TCP round trip on loopback, ", sizes.out, " B out, ",
                                 sizes.back, " B back"),
                    std::nullopt);
  figure.target_note = kFloorNote;
  return figure;
}

}  // namespace

absl::StatusOr<Figure> GrpcEchoUnaryFigure(const WireBench& bench, const std::string& env_id) {
  return EchoAgainstRoundTrip(bench, env_id, GrpcEchoProbe::Mode::kUnary);
}

absl::StatusOr<Figure> GrpcEchoStreamFigure(const WireBench& bench, const std::string& env_id) {
  return EchoAgainstRoundTrip(bench, env_id, GrpcEchoProbe::Mode::kStream);
}

absl::StatusOr<Figure> StreamingStepVsGrpcEchoFigure(const WireBench& bench,
                                                     const std::string& env_id) {
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> step,
                   RemoteStepProbe::Make(bench.server_target, env_id, {.streaming = true}));
  const StepSizes sizes{.out = step->request_bytes(), .back = step->response_bytes()};
  ASSIGN_OR_RETURN(
      std::unique_ptr<GrpcEchoProbe> echo,
      GrpcEchoProbe::Make(bench.echo_target, GrpcEchoProbe::Mode::kStream, sizes.out, sizes.back));
  ASSIGN_OR_RETURN(InterleavedSamples samples,
                   MeasureInterleaved(step->probe(), echo->probe(), bench.options));
  RETURN_IF_ERROR(step->Close());
  Figure figure =
      LatencyFigure(absl::StrCat("streaming_step_vs_grpc_echo/", env_id), std::move(samples),
                    absl::StrCat("bare gRPC echo on one Stream call (bench/echo.proto), ",
                                 sizes.out, " B out, ", sizes.back, " B back"),
                    std::nullopt);
  figure.target_note = "1x is gRPC's floor";
  return figure;
}

}  // namespace gymrpc::bench
