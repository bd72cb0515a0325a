#include "bench/noisy_neighbour_figure.h"

#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "bench/latency_figure.h"
#include "bench/noisy_neighbour.h"
#include "bench/remote_step_probe.h"
#include "common/status_macros.h"

namespace gymrpc::bench {

absl::StatusOr<Figure> NoisyNeighbourFigure(const std::string& target,
                                            const InterleaveOptions& options) {
  constexpr char kEnvId[] = "CartPole-v1";
  ASSIGN_OR_RETURN(std::unique_ptr<RemoteStepProbe> step,
                   RemoteStepProbe::Make(target, kEnvId, {.streaming = false}));
  NoisyNeighbour neighbour(target);
  const Probe stepping = step->probe();
  // Untimed before each step: the neighbour running, or paused once its round is over.
  auto with = [&](absl::Status (NoisyNeighbour::*state)()) {
    return Probe{.prepare = [&neighbour, &stepping, state]() -> absl::Status {
                   RETURN_IF_ERROR((neighbour.*state)());
                   return stepping.prepare();
                 },
                 .run = stepping.run};
  };
  ASSIGN_OR_RETURN(
      InterleavedSamples samples,
      MeasureInterleaved(with(&NoisyNeighbour::Run), with(&NoisyNeighbour::Pause), options));
  RETURN_IF_ERROR(neighbour.Pause());
  const int rounds = neighbour.rounds();
  RETURN_IF_ERROR(step->Close());
  Figure figure = LatencyFigure(
      absl::StrCat("noisy_neighbour_step/", kEnvId), std::move(samples),
      absl::StrCat("the same unary step while the neighbour is paused; the neighbour, on a "
                   "channel of its own, made a 100x100 GridWorld-v0 with slip, got its "
                   "transition model and closed it, ",
                   rounds, " times in the run"),
      std::nullopt);
  figure.target_note = "p99 ratio: near 1 when expensive calls leave steps alone";
  return figure;
}

}  // namespace gymrpc::bench
