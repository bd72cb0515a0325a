// LoopOptions: how the training loops (Train, loop.h, and TrainVector, vector_loop.h) train: the
// budget, seeds, evaluations, early stop, logs, reconnects, checkpoints, TensorBoard and resuming.
#ifndef GYMRPC_RL_TRAIN_LOOP_OPTIONS_H_
#define GYMRPC_RL_TRAIN_LOOP_OPTIONS_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "absl/status/status.h"

namespace gymrpc::train {

struct LoopOptions {
  // The budget: training stops at whichever is reached first; 0 means no limit (at least one
  // must be set).
  int64_t max_steps = 0;
  int64_t max_episodes = 0;
  // The training environment is reset with `seed` once, then without a seed, so the whole run
  // is one reproducible stream (as Gymnasium's reset(seed) semantics intend). An environment
  // made again (after a reconnect, or in a resumed run) starts a new stream: its first reset is
  // seeded with seed + the steps done so far.
  uint64_t seed = 0;
  // Evaluate the greedy policy every this many steps or episodes (0: only at the end).
  int64_t eval_every_steps = 0;
  int64_t eval_every_episodes = 0;
  // Episodes per evaluation; episode k of every evaluation is reset with eval_seed + k, so
  // evaluations are comparable with each other.
  int eval_episodes = 10;
  uint64_t eval_seed = 1'000'000;
  // The final evaluation of the kept policy uses fresh seeds final_eval_seed + k.
  uint64_t final_eval_seed = 2'000'000;
  // Stop early once a periodic evaluation's mean return reaches this (as Stable-Baselines3's
  // StopTrainingOnRewardThreshold); mid-episode with a step-counted evaluation.
  std::optional<double> stop_at_eval_return;
  // Where episodes.csv, eval.csv, policy (the last) and best_policy go; must exist. Empty: no
  // logs, and the best policy is kept in a temporary directory removed at the end.
  std::string out_dir;
  // A one-line live progress display on stderr.
  bool show_progress = false;

  // When a call on an environment fails because the environment is gone, with UNAVAILABLE (its
  // server went away) or NOT_FOUND (a restarted server, or one that closed it for being idle),
  // the loop makes it again (Env::Reconnect, which waits for the server) and goes on with the
  // agent it has: the training episode in flight is dropped (the agent is told it ended; it is
  // neither logged nor counted as an episode, though its steps stay counted) and an interrupted
  // evaluation starts over. This many reconnects with no training step between them end the
  // run with the last failure; 0 never reconnects.
  int max_reconnects_in_a_row = 5;
  // Called before each reconnect with the failure that caused it (for a log line).
  std::function<void(const absl::Status& failure)> on_reconnect;
  // With out_dir: a checkpoint (checkpoint.h) every this many steps, after every periodic
  // evaluation and at the end of training; 0: none. A checkpoint holds the agent as
  // Agent::Save writes it (a replay buffer or an optimiser's moments are not in it).
  int64_t checkpoint_every_steps = 0;
  // With out_dir: also write TensorBoard event files (rl/tensorboard/event_writer.h)
  // in out_dir/tensorboard, against the total step: train/episode_return,
  // train/episode_length and the agent's metrics (train/<name>) per episode, eval/mean_return,
  // eval/std_return and eval/mean_length per evaluation. A resumed run adds a file of its own.
  bool tensorboard = false;
  // Continue the run whose checkpoint is in out_dir: the agent is loaded from it, the counts,
  // best evaluation and wall time go on from it, and the CSV logs keep their rows up to it and
  // grow from there (rows logged after it, by a process that died, are dropped). The budget is
  // this run's (in all, the checkpoint's steps and episodes included). Without a checkpoint in
  // out_dir the run starts from the beginning.
  bool resume = false;
};

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_LOOP_OPTIONS_H_
