// DIR/runs/<run>/final_eval.csv (and the baseline's): the episodes of a final evaluation one by
// one (episode, seed, return, length), which the training loop only summarises; the heatmaps'
// maximum is taken over them.
#ifndef GYMRPC_RL_SWEEP_EVALUATION_FILE_H_
#define GYMRPC_RL_SWEEP_EVALUATION_FILE_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "rl/train/evaluation.h"

namespace gymrpc::sweep {

// Episode k was reset with first_seed + k. Written atomically (common/atomic_file.h), whose
// errors name the file.
absl::Status WriteEvaluationFile(const std::string& path, const train::Evaluation& evaluation,
                                 uint64_t first_seed);

// The largest return of `evaluation` (0 without episodes).
double MaxReturn(const train::Evaluation& evaluation);
double MinReturn(const train::Evaluation& evaluation);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_EVALUATION_FILE_H_
