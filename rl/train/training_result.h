// TrainingResult: what a training loop (Train, TrainVector) returns: the counts, the returns of
// the episodes it trained, the best periodic evaluation, and the final evaluation of the kept
// policy.
#ifndef GYMRPC_RL_TRAIN_TRAINING_RESULT_H_
#define GYMRPC_RL_TRAIN_TRAINING_RESULT_H_

#include <cstdint>
#include <vector>

#include "rl/train/evaluation.h"

namespace gymrpc::train {

struct TrainingResult {
  // In all, a resumed run's checkpoint included.
  int64_t steps = 0;
  int64_t episodes = 0;
  // Those of the episodes this call trained.
  std::vector<double> episode_returns;
  // The best periodic evaluation's mean return (when there was one) and its step.
  double best_eval_mean_return = 0.0;
  int64_t best_eval_step = -1;
  // An evaluation reached LoopOptions::stop_at_eval_return before the budget ran out.
  bool stopped_early = false;
  // The kept policy on fresh seeds.
  Evaluation final_evaluation;
  // Environments made again after they were lost (LoopOptions::max_reconnects_in_a_row).
  int64_t reconnects = 0;
  // The step of the checkpoint this run resumed from; -1 when it started from the beginning.
  int64_t resumed_from_step = -1;
};

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_TRAINING_RESULT_H_
