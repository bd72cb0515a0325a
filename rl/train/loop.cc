#include "rl/train/loop.h"

#include <cmath>
#include <memory>
#include <numeric>
#include <optional>

#include "common/status_macros.h"
#include "rl/train/training_bookkeeping.h"

namespace gymrpc::train {

absl::StatusOr<Evaluation> Evaluate(client::Env& env, agents::Agent& agent, int episodes,
                                    uint64_t first_seed, const EvaluationStepCallback& on_step) {
  Evaluation evaluation;
  for (int k = 0; k < episodes; ++k) {
    ASSIGN_OR_RETURN(ResetResult reset, env.Reset(first_seed + k, {}));
    Tensor observation = std::move(reset.observation);
    double episode_return = 0.0;
    int64_t length = 0;
    for (bool done = false; !done;) {
      ASSIGN_OR_RETURN(StepResult step, env.Step(agent.Act(observation, /*explore=*/false)));
      if (on_step) on_step(k, step);
      episode_return += step.reward;
      ++length;
      done = step.terminated || step.truncated;
      observation = std::move(step.observation);
    }
    evaluation.returns.push_back(episode_return);
    evaluation.lengths.push_back(length);
  }
  if (episodes > 0) {
    const double n = episodes;
    evaluation.mean_return =
        std::accumulate(evaluation.returns.begin(), evaluation.returns.end(), 0.0) / n;
    double squares = 0.0;
    for (double r : evaluation.returns)
      squares += (r - evaluation.mean_return) * (r - evaluation.mean_return);
    evaluation.std_return = std::sqrt(squares / n);
    evaluation.mean_length =
        std::accumulate(evaluation.lengths.begin(), evaluation.lengths.end(), 0.0) / n;
  }
  return evaluation;
}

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
