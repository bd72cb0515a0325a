// Checkpoint: where a training run stands, written into its out directory as it trains, so that
// a new process can continue the run from there (LoopOptions::resume, gymrpc-train --resume)
// after the first one died.
//
// DIR/checkpoint is a text file of "key value" lines, the first "gymrpc-checkpoint 1": the
// counts of steps, episodes and evaluations done, the best evaluation, whether it stopped the
// run, the wall time so far, and the agent file saved with it, DIR/checkpoint_policy_N (N
// numbers the run's checkpoints). The agent goes to its new file first and the checkpoint file
// is then replaced atomically (common/atomic_file.h), so a process killed at any instant leaves a
// checkpoint that names a whole agent file; older agent files are removed after.
#ifndef GYMRPC_RL_TRAIN_CHECKPOINT_H_
#define GYMRPC_RL_TRAIN_CHECKPOINT_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "rl/agents/agent.h"

namespace gymrpc::train {

struct Checkpoint {
  int64_t steps = 0;
  // Finished episodes: the rows of episodes.csv that go with the checkpoint.
  int64_t episodes = 0;
  // Evaluations done: the rows of eval.csv that go with it.
  int64_t evaluations = 0;
  // The best periodic evaluation's mean return and step; best_eval_step is -1 before one.
  double best_eval_mean_return = 0.0;
  int64_t best_eval_step = -1;
  // An evaluation reached LoopOptions::stop_at_eval_return.
  bool stopped_early = false;
  double wall_seconds = 0.0;
  // The run's checkpoints so far, this one included.
  int64_t number = 0;
  // The agent file, a name inside the directory (set by SaveCheckpoint).
  std::string policy_file;
};

// Saves `agent` to DIR/checkpoint_policy_<checkpoint.number>, then writes `checkpoint` naming it
// to DIR/checkpoint, then removes the agent files of earlier checkpoints. The errors of the
// agent's Save, or WriteFileAtomically's, naming the file that could not be written.
absl::Status SaveCheckpoint(const std::string& dir, const agents::Agent& agent,
                            Checkpoint checkpoint);

// The checkpoint in `dir`. NotFound when there is none; DataLoss, naming the problem, for a
// file that is not a whole checkpoint or names an agent file that is missing.
absl::StatusOr<Checkpoint> ReadCheckpoint(const std::string& dir);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_CHECKPOINT_H_
