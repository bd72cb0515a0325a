#include "rl/train/evaluation.h"

#include <cmath>
#include <numeric>
#include <utility>

#include "common/status_macros.h"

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

}  // namespace gymrpc::train
