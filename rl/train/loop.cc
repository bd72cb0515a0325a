#include "rl/train/loop.h"

#include <memory>
#include <optional>
#include <utility>

#include "common/status_macros.h"
#include "rl/train/training_bookkeeping.h"

namespace gymrpc::train {

absl::StatusOr<TrainingResult> Train(client::Env& env, client::Env& eval_env, agents::Agent& agent,
                                     const LoopOptions& options) {
  ASSIGN_OR_RETURN(std::unique_ptr<TrainingBookkeeping> training,
                   TrainingBookkeeping::Start(eval_env, agent, options));
  const auto reconnect = [&env] { return env.Reconnect(); };
  // Seeded when the environment is new: at the start, and after it was made again.
  std::optional<uint64_t> seed = options.seed + training->steps();
  while (training->BudgetLeft()) {
    absl::StatusOr<ResetResult> reset = env.Reset(seed, {});
    if (!reset.ok()) {
      RETURN_IF_ERROR(training->ReconnectAfter(reset.status(), reconnect));
      seed = options.seed + training->steps();
      continue;
    }
    seed.reset();
    Tensor observation = std::move(reset->observation);
    double episode_return = 0.0;
    int64_t length = 0;
    bool terminated = false;
    bool lost = false;
    for (bool done = false; !done;) {
      Tensor action = agent.Act(observation, /*explore=*/true);
      absl::StatusOr<StepResult> step = env.Step(action);
      if (!step.ok()) {
        training->DropEpisode();
        RETURN_IF_ERROR(training->ReconnectAfter(step.status(), reconnect));
        lost = true;
        break;
      }
      episode_return += step->reward;
      ++length;
      terminated = step->terminated;
      done = step->terminated || step->truncated;
      agent.Observe({std::move(observation), std::move(action), step->reward, step->observation,
                     step->terminated, step->truncated});
      observation = std::move(step->observation);
      RETURN_IF_ERROR(training->CountStep());
      // A step budget may end the run mid-episode; the episode is logged as cut short.
      if (training->MustStopNow()) done = true;
    }
    if (lost) {
      seed = options.seed + training->steps();
      continue;
    }
    RETURN_IF_ERROR(training->EndEpisode(episode_return, length, terminated));
  }
  return training->Finish();
}

}  // namespace gymrpc::train
