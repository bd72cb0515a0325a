#include "bench/training_figures.h"

#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "bench/interleave.h"
#include "client_cpp/remote_env.h"
#include "client_cpp/remote_vector_env.h"
#include "common/status_macros.h"
#include "envs/physics/register_physics.h"
#include "envs/registry.h"
#include "envs/toy_text/register_toy_text.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/train/loop.h"
#include "rl/train/vector_loop.h"
#include "tests/unit/test_envs.h"

namespace gymrpc::bench {
namespace {

constexpr uint64_t kSeed = 0;

// The DQN on CartPole of the learning tests (tuned_hyperparameters.h).
agents::Hyperparameters DqnSettings() {
  absl::StatusOr<std::map<std::string, std::string>> tuned =
      agents::TunedHyperparameters("dqn", "CartPole-v1");
  if (!tuned.ok()) {  // The table is constant: a programming error.
    std::cerr << tuned.status() << "\n";
    std::abort();
  }
  return agents::Hyperparameters(*tuned);
}

// One training run of a side, on a fresh agent.
using Trainer = std::function<absl::StatusOr<train::TrainingResult>(agents::Agent& agent)>;

// One side of the figure: a training run per timed call, with a fresh agent for the given
// spaces made untimed before each.
class TrainingRuns {
 public:
  TrainingRuns(Space observation_space, Space action_space, Trainer trainer)
      : observation_space_(std::move(observation_space)),
        action_space_(std::move(action_space)),
        trainer_(std::move(trainer)) {}

  // Refers to this object, which must outlive it.
  Probe probe() {
    return Probe{
        .prepare = [this]() -> absl::Status {
          agents::Hyperparameters settings = DqnSettings();
          ASSIGN_OR_RETURN(
              agent_, agents::MakeAgent("dqn", observation_space_, action_space_, settings, kSeed));
          return absl::OkStatus();
        },
        .run = [this]() -> absl::Status {
          ASSIGN_OR_RETURN(train::TrainingResult result, trainer_(*agent_));
          const std::vector<int64_t>& lengths = result.final_evaluation.lengths;
          steps_taken_.push_back(result.steps +
                                 std::accumulate(lengths.begin(), lengths.end(), int64_t{0}));
          return absl::OkStatus();
        },
    };
  }

  // The env-steps of each run, in order (there is no warm-up: every run is timed).
  const std::vector<int64_t>& steps_taken() const { return steps_taken_; }

 private:
  Space observation_space_;
  Space action_space_;
  Trainer trainer_;
  std::unique_ptr<agents::Agent> agent_;
  std::vector<int64_t> steps_taken_;
};

absl::StatusOr<std::unique_ptr<client::Env>> MakeInProcess(const envs::Registry& registry,
                                                           const std::string& env_id) {
  ASSIGN_OR_RETURN(std::unique_ptr<envs::Env> env, registry.Make(env_id));
  return std::make_unique<testing::InProcessEnv>(std::move(env));
}

// Steps per second from each run's time and steps: p50 at the median time per step, p99 at
// the 99th-percentile one (the slow tail of a rate is its low end).
Percentiles Rates(const std::vector<double>& run_us, const std::vector<int64_t>& steps) {
  std::vector<double> us_per_step;
  for (size_t i = 0; i < run_us.size(); ++i) us_per_step.push_back(run_us[i] / steps[i]);
  const Percentiles time = ComputePercentiles(std::move(us_per_step));
  return {.p50 = 1e6 / time.p50, .p99 = 1e6 / time.p99};
}

}  // namespace

absl::StatusOr<Figure> DqnTrainingThroughputFigure(const TrainingBench& bench,
                                                   const std::string& env_id) {
  const train::LoopOptions options = {.max_steps = bench.steps, .seed = kSeed, .eval_episodes = 1};
  envs::Registry registry;
  RETURN_IF_ERROR(envs::RegisterToyTextEnvs(registry));
  RETURN_IF_ERROR(envs::RegisterPhysicsEnvs(registry));
  ASSIGN_OR_RETURN(std::unique_ptr<client::Env> local, MakeInProcess(registry, env_id));
  ASSIGN_OR_RETURN(std::unique_ptr<client::Env> local_eval, MakeInProcess(registry, env_id));
  ASSIGN_OR_RETURN(std::unique_ptr<client::Env> remote_eval,
                   client::RemoteEnv::Make(bench.server_target, env_id));
  std::unique_ptr<client::Env> remote;
  std::unique_ptr<client::RemoteVectorEnv> remote_vector;
  Trainer wire_trainer;
  if (bench.num_envs > 0) {
    ASSIGN_OR_RETURN(
        remote_vector,
        client::RemoteVectorEnv::Make(
            grpc::CreateChannel(bench.server_target, grpc::InsecureChannelCredentials()), env_id,
            bench.num_envs, {}, {.autoreset_mode = AutoresetMode::kSameStep}));
    wire_trainer = [&](agents::Agent& agent) {
      return train::TrainVector(*remote_vector, *remote_eval, agent, options);
    };
  } else {
    ASSIGN_OR_RETURN(remote, client::RemoteEnv::Make(bench.server_target, env_id));
    wire_trainer = [&](agents::Agent& agent) {
      return train::Train(*remote, *remote_eval, agent, options);
    };
  }
  TrainingRuns wire(local->observation_space(), local->action_space(), wire_trainer);
  TrainingRuns in_process(
      local->observation_space(), local->action_space(),
      [&](agents::Agent& agent) { return train::Train(*local, *local_eval, agent, options); });
  ASSIGN_OR_RETURN(InterleavedSamples samples,
                   MeasureInterleaved(wire.probe(), in_process.probe(),
                                      {.warmup = 0, .samples = bench.runs, .block = 1}));
  const std::string how = bench.num_envs > 0
                              ? absl::StrCat("over the wire on a vector environment of ",
                                             bench.num_envs, " copies (TrainVector)")
                              : std::string("over the wire, one environment (Train)");
  return Figure{
      .name = bench.num_envs > 0
                  ? absl::StrCat("training_throughput/dqn_", env_id, "_x", bench.num_envs)
                  : absl::StrCat("training_throughput/dqn_", env_id),
      .unit = "steps/s",
      .value = Rates(samples.subject_us, wire.steps_taken()),
      .baseline = absl::StrCat("the same DQN training, ", bench.steps,
                               " steps and one evaluation episode, environment in-process; "
                               "subject: ",
                               how),
      .baseline_value = Rates(samples.baseline_us, in_process.steps_taken()),
      .samples = bench.runs,
      .target_ratio_p50 = 0.8,
      .higher_is_better = true,
  };
}

}  // namespace gymrpc::bench
