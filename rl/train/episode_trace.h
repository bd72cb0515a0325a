// EpisodeTrace: everything one episode showed, step by step, as a CSV that a plot script draws
// (scripts/plot_episode.py: position against setpoint, velocity and acceleration, the action and
// the accumulated reward, stacked, for the elevator; angle, distance and force for the pendulum
// on a cart). TraceRecorder sits between an environment and whatever acts on it (an agent, a
// frame stack), so the trace holds the environment's own observations whatever the agent sees.
//
// Columns: step (0 for the reset), time (info["time"] when the environment gives it, else the
// step), reward (0 on the reset row), return (accumulated), terminated, truncated, observation_i
// for each element of the observation (flattened), action_i for each element of the action
// (empty on the reset row), then info_KEY for every info key whose value is a number or a bool
// on the reset row, in key order (later steps without the key leave it empty).
#ifndef GYMRPC_RL_TRAIN_EPISODE_TRACE_H_
#define GYMRPC_RL_TRAIN_EPISODE_TRACE_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/env.h"
#include "common/gym_types.h"

namespace gymrpc::train {

struct TracedStep {
  Tensor observation;
  std::optional<Tensor> action;  // None for the reset.
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  Struct info;
};

class TraceRecorder final : public client::Env {
 public:
  explicit TraceRecorder(std::unique_ptr<client::Env> env) : env_(std::move(env)) {}

  const Space& observation_space() const override { return env_->observation_space(); }
  const Space& action_space() const override { return env_->action_space(); }
  // Starts a new trace.
  absl::StatusOr<ResetResult> Reset(std::optional<uint64_t> seed, const Struct& options) override;
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override { return env_->Render(); }
  absl::Status Close() override { return env_->Close(); }

  // The reset and every step since, in order.
  const std::vector<TracedStep>& trace() const { return trace_; }

 private:
  std::unique_ptr<client::Env> env_;
  std::vector<TracedStep> trace_;
};

// Writes `trace` (which starts with its reset) to `path` atomically; InvalidArgument for an
// empty trace, the writer's errors.
absl::Status WriteTraceCsv(const std::vector<TracedStep>& trace, const std::string& path);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_EPISODE_TRACE_H_
