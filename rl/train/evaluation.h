// Evaluate: the greedy policy of an agent played on seeded episodes, and the Evaluation it
// returns (returns, lengths, their mean and spread). The training loops evaluate with it as
// they go and at the end; gymrpc-train --load and gymrpc-sweep's baseline evaluate with it alone.
#ifndef GYMRPC_RL_TRAIN_EVALUATION_H_
#define GYMRPC_RL_TRAIN_EVALUATION_H_

#include <cstdint>
#include <functional>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/env.h"
#include "common/gym_types.h"
#include "rl/agents/agent.h"

namespace gymrpc::train {

struct Evaluation {
  std::vector<double> returns;
  std::vector<int64_t> lengths;
  double mean_return = 0.0;
  double std_return = 0.0;
  double mean_length = 0.0;
};

// Sees every step of an evaluation, for figures beyond the return (a tracking error, a peak
// acceleration); `episode` counts from 0.
using EvaluationStepCallback = std::function<void(int episode, const StepResult& step)>;

// Plays `episodes` greedy episodes, episode k reset with first_seed + k.
absl::StatusOr<Evaluation> Evaluate(client::Env& env, agents::Agent& agent, int episodes,
                                    uint64_t first_seed,
                                    const EvaluationStepCallback& on_step = nullptr);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_EVALUATION_H_
