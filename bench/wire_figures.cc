#include "bench/wire_figures.h"

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "bench/latency_figure.h"
#include "bench/remote_step_probe.h"
#include "client_cpp/remote_vector_env.h"
#include "common/rng.h"
#include "common/status_macros.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "envs/vector_env.h"
#include "gymrpc/v1/env_service.pb.h"
#include "wire/convert.h"
#include "wire/results_convert.h"

namespace gymrpc::bench {
namespace {

// Step (the figure "<name>/<env_id>") through the server at `target` against a raw round trip of
// its messages' sizes on `ping_pong`, `transport` naming that baseline.
absl::StatusOr<Figure> StepAgainstRoundTrip(const WireBench& bench, const std::string& target,
                                            PingPongClient& ping_pong, const std::string& transport,
                                            const std::string& env_id, const std::string& name,
                                            const client::MakeOptions& options,
                                            std::optional<double> target_ratio_p50) {
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> step,
                   RemoteStepProbe::Make(target, env_id, options));
  const size_t out = step->request_bytes();
  const size_t back = step->response_bytes();
  const Probe round_trip{.run = [&] { return ping_pong.RoundTrip(out, back); }};
  ASSIGN_OR_RETURN(InterleavedSamples samples,
                   MeasureInterleaved(step->probe(), round_trip, bench.options));
  RETURN_IF_ERROR(step->Close());
  return LatencyFigure(
      absl::StrCat(name, "/", env_id), std::move(samples),
      absl::StrCat("raw ", transport, " round trip, ", out, " B out, ", back, " B back"),
      target_ratio_p50);
}

constexpr char kTcp[] = "TCP on loopback";

// Where a step probe steps: the server's target and how RemoteEnv is made there.
struct StepRoute {
  std::string target;
  client::MakeOptions options;
};

// Step over `subject` against Step over `baseline` (the figure "<name>/<env_id>"), each on an
// environment of its own, the same actions: what one way saves over the other. No target.
absl::StatusOr<Figure> StepAgainstStep(const WireBench& bench, const std::string& name,
                                       const std::string& env_id, const StepRoute& subject,
                                       const StepRoute& baseline,
                                       const std::string& baseline_label) {
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> subject_step,
                   RemoteStepProbe::Make(subject.target, env_id, subject.options));
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> baseline_step,
                   RemoteStepProbe::Make(baseline.target, env_id, baseline.options));
  ASSIGN_OR_RETURN(
      InterleavedSamples samples,
      MeasureInterleaved(subject_step->probe(), baseline_step->probe(), bench.options));
  RETURN_IF_ERROR(subject_step->Close());
  RETURN_IF_ERROR(baseline_step->Close());
  return LatencyFigure(absl::StrCat(name, "/", env_id), std::move(samples), baseline_label,
                       std::nullopt);
}

// The budget of a vector step: 2x the round trip plus 1.4x the in-process steps spread
// over the cores.
constexpr double kRoundTripFactor = 2.0;
constexpr double kInProcessFactor = 1.4;
constexpr uint64_t kVectorSeed = 42;
// Action batches drawn beforehand and used in turn (sampling is not timed).
constexpr int kActionBatches = 64;

// `fn`'s wall time in microseconds, added to `out`.
absl::Status TimeInto(const std::function<absl::Status()>& fn, std::vector<double>& out) {
  const auto start = std::chrono::steady_clock::now();
  RETURN_IF_ERROR(fn());
  const auto end = std::chrono::steady_clock::now();
  out.push_back(std::chrono::duration<double, std::micro>(end - start).count());
  return absl::OkStatus();
}

// The answer as the server sends it to RemoteVectorEnv, which asks for packed infos.
v1::VectorStepResponse VectorStepResponseOf(const VectorStepResult& result) {
  v1::VectorStepResponse response;
  wire::VectorStepResultToProto(result, /*pack_infos=*/true, &response);
  return response;
}

}  // namespace

absl::StatusOr<Figure> UnaryStepFigure(const WireBench& bench, const std::string& env_id) {
  return StepAgainstRoundTrip(bench, bench.server_target, *bench.ping_pong, kTcp, env_id,
                              "unary_step", {.streaming = false}, 2.0);
}

absl::StatusOr<Figure> StreamingStepFigure(const WireBench& bench, const std::string& env_id) {
  return StepAgainstRoundTrip(bench, bench.server_target, *bench.ping_pong, kTcp, env_id,
                              "streaming_step", {.streaming = true}, 1.3);
}

absl::StatusOr<Figure> UnixStreamingStepFigure(const WireBench& bench, const std::string& env_id) {
  return StepAgainstRoundTrip(bench, bench.unix_server_target, *bench.ping_pong, kTcp, env_id,
                              "unix_streaming_step", {.streaming = true}, 1.3);
}

absl::StatusOr<Figure> UnixStreamingStepVsUnixRoundTripFigure(const WireBench& bench,
                                                              const std::string& env_id) {
  return StepAgainstRoundTrip(bench, bench.unix_server_target, *bench.unix_ping_pong, "Unix-socket",
                              env_id, "unix_streaming_step_vs_unix_round_trip", {.streaming = true},
                              std::nullopt);
}

absl::StatusOr<Figure> UnixVsTcpStreamingStepFigure(const WireBench& bench,
                                                    const std::string& env_id) {
  return StepAgainstStep(
      bench, "unix_vs_tcp_streaming_step", env_id, {bench.unix_server_target, {.streaming = true}},
      {bench.server_target, {.streaming = true}},
      "streaming Step over TCP on loopback, same server, environment and actions");
}

absl::StatusOr<Figure> StreamingVsUnaryStepFigure(const WireBench& bench,
                                                  const std::string& env_id) {
  return StepAgainstStep(bench, "streaming_vs_unary_step", env_id,
                         {bench.server_target, {.streaming = true}},
                         {bench.server_target, {.streaming = false}},
                         "unary Step through RemoteEnv, same environment and actions");
}

absl::StatusOr<Figure> VectorStepFigure(const WireBench& bench, const std::string& env_id,
                                        int num_envs, const InterleaveOptions& options) {
  auto channel = grpc::CreateChannel(bench.server_target, grpc::InsecureChannelCredentials());
  ASSIGN_OR_RETURN(std::unique_ptr<client::RemoteVectorEnv> remote,
                   client::RemoteVectorEnv::Make(channel, env_id, num_envs));
  envs::Registry registry;
  RETURN_IF_ERROR(envs::RegisterToyTextEnvs(registry));
  RETURN_IF_ERROR(envs::RegisterPhysicsEnvs(registry));
  // No pool: the copies step one after the other on this thread.
  ASSIGN_OR_RETURN(std::unique_ptr<envs::VectorEnv> local,
                   envs::MakeVectorEnv(registry, env_id, num_envs));

  Rng rng(kVectorSeed);
  std::vector<Tensor> actions;
  for (int i = 0; i < kActionBatches; ++i) actions.push_back(remote->action_space().Sample(rng));
  RETURN_IF_ERROR(remote->Reset(kVectorSeed).status());
  RETURN_IF_ERROR(local->Reset(kVectorSeed, {}).status());

  // The sizes of a real step's messages, as RemoteVectorEnv sends them.
  ASSIGN_OR_RETURN(VectorStepResult first, remote->Step(actions[0]));
  v1::VectorStepRequest request;
  request.set_handle(remote->handle());
  wire::TensorToProto(actions[0], request.mutable_actions());
  const size_t out = request.ByteSizeLong();
  const size_t back = VectorStepResponseOf(first).ByteSizeLong();

  // Autoreset next-step: ended copies reset inside Step, so neither side needs a prepare.
  size_t remote_next = 1;
  const Probe vector_step{.run = [&]() -> absl::Status {
    RETURN_IF_ERROR(remote->Step(actions[remote_next]).status());
    remote_next = (remote_next + 1) % actions.size();
    return absl::OkStatus();
  }};
  // The baseline's two parts, timed one after the other within one baseline call, so both are
  // interleaved with the subject alike; the call's own time is not used.
  std::vector<double> round_trip_us;
  std::vector<double> in_process_us;
  size_t local_next = 0;
  const std::function<absl::Status()> round_trip_call = [&] {
    return bench.ping_pong->RoundTrip(out, back);
  };
  const std::function<absl::Status()> in_process_call = [&]() -> absl::Status {
    RETURN_IF_ERROR(local->Step(actions[local_next]).status());
    local_next = (local_next + 1) % actions.size();
    return absl::OkStatus();
  };
  const Probe budget{.run = [&]() -> absl::Status {
    RETURN_IF_ERROR(TimeInto(round_trip_call, round_trip_us));
    return TimeInto(in_process_call, in_process_us);
  }};
  ASSIGN_OR_RETURN(InterleavedSamples samples, MeasureInterleaved(vector_step, budget, options));
  RETURN_IF_ERROR(remote->Close());

  // The warm-up's calls were timed too; keep the measured ones only.
  round_trip_us.erase(round_trip_us.begin(), round_trip_us.end() - samples.baseline_us.size());
  in_process_us.erase(in_process_us.begin(), in_process_us.end() - samples.baseline_us.size());
  const Percentiles round_trip = ComputePercentiles(std::move(round_trip_us));
  const Percentiles in_process = ComputePercentiles(std::move(in_process_us));
  // The server steps the copies on min(N, threads) workers of its pool.
  const int cores = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, num_envs);
  const auto budget_of = [cores](double round_trip_part, double in_process_part) {
    return kRoundTripFactor * round_trip_part + kInProcessFactor * in_process_part / cores;
  };
  const int64_t count = static_cast<int64_t>(samples.subject_us.size());
  const Percentiles value = ComputePercentiles(std::move(samples.subject_us));
  return Figure{
      .name = absl::StrCat("vector_step/", env_id, "_x", num_envs),
      .unit = "us",
      .value = value,
      .baseline = absl::StrFormat(
          "2 x raw TCP round trip (%d B out, %d B back; p50 %.1f us) + 1.4 x %d copies stepped "
          "in-process on one thread (p50 %.1f us) / %d cores; vector step p50 = %.0f env-steps/s",
          out, back, round_trip.p50, num_envs, in_process.p50, cores, num_envs * 1e6 / value.p50),
      .baseline_value = {.p50 = budget_of(round_trip.p50, in_process.p50),
                         .p99 = budget_of(round_trip.p99, in_process.p99)},
      .samples = count,
      .target_ratio_p50 = 1.0,
  };
}

}  // namespace gymrpc::bench
