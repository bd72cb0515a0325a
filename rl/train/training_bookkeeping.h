// TrainingBookkeeping: the bookkeeping of one training, which Train and TrainVector share: the
// budget, the per-episode log and progress line, the periodic evaluations that keep the best policy
// (and may stop the run early), checkpoints and resuming from one, reconnecting environments that
// were lost, and the final evaluation of the kept policy. The loops only step environments and show
// the agent its experience.
#ifndef GYMRPC_RL_TRAIN_TRAINING_BOOKKEEPING_H_
#define GYMRPC_RL_TRAIN_TRAINING_BOOKKEEPING_H_

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/env.h"
#include "rl/agents/agent.h"
#include "rl/tensorboard/event_writer.h"
#include "rl/train/checkpoint.h"
#include "rl/train/csv_writer.h"
#include "rl/train/evaluation.h"
#include "rl/train/loop_options.h"
#include "rl/train/progress_line.h"
#include "rl/train/training_result.h"

namespace gymrpc::train {

class TrainingBookkeeping {
 public:
  // InvalidArgument without a budget, or resuming without out_dir; the logs' errors when they
  // cannot be opened; with LoopOptions::resume, the checkpoint's or the agent's Load's errors.
  static absl::StatusOr<std::unique_ptr<TrainingBookkeeping>> Start(client::Env& eval_env,
                                                                    agents::Agent& agent,
                                                                    const LoopOptions& options);
  ~TrainingBookkeeping();

  // Neither budget is spent and no evaluation stopped the run.
  bool BudgetLeft() const;
  // The step budget is spent, or an evaluation stopped the run: end the episode now.
  bool MustStopNow() const;
  // The steps done, a resumed run's checkpoint included.
  int64_t steps() const { return result_.steps; }
  // Counts one environment step, evaluating and checkpointing when the schedules say so.
  absl::Status CountStep();
  // Counts one finished (or cut) training episode: tells the agent, logs it, and evaluates
  // when the episode schedule says so.
  absl::Status EndEpisode(double episode_return, int64_t length, bool terminated);
  // Drops a training episode that a lost environment cut short: the agent is told it ended,
  // and nothing is counted or logged.
  void DropEpisode();
  // After `failure` of a call on an environment: OK once `reconnect` made the environment again,
  // when the failure says it is gone (UNAVAILABLE, NOT_FOUND) and reconnects are left
  // (LoopOptions::max_reconnects_in_a_row); otherwise the failure, or the reconnect's.
  absl::Status ReconnectAfter(const absl::Status& failure,
                              const std::function<absl::Status()>& reconnect);
  // Saves the last policy and a last checkpoint, restores the best evaluated policy and
  // evaluates it on fresh seeds.
  absl::StatusOr<TrainingResult> Finish();

 private:
  class OutDirectory;
  TrainingBookkeeping(client::Env& eval_env, agents::Agent& agent, const LoopOptions& options,
                      std::unique_ptr<OutDirectory> directory);
  // Takes the agent, counts and best evaluation from `checkpoint`.
  absl::Status ResumeFrom(const Checkpoint& checkpoint);
  absl::Status EvaluateAndKeepBest();
  // Evaluate on the evaluation environment, reconnecting it (and starting over) when it is lost.
  absl::StatusOr<Evaluation> EvaluateWithReconnects(uint64_t first_seed);
  bool checkpointing() const;
  // A checkpoint, unless nothing was counted since the last one.
  absl::Status WriteCheckpoint();

  client::Env& eval_env_;
  agents::Agent& agent_;
  const LoopOptions options_;
  std::unique_ptr<OutDirectory> directory_;
  std::unique_ptr<CsvWriter> episodes_csv_;
  std::unique_ptr<CsvWriter> eval_csv_;
  std::unique_ptr<tensorboard::EventWriter> events_;  // With LoopOptions::tensorboard.
  std::vector<std::string> metric_names_;
  TrainingResult result_;
  ProgressLine progress_;
  std::deque<double> recent_;
  std::chrono::steady_clock::time_point start_;
  bool has_best_ = false;
  int64_t next_eval_step_;
  int64_t evaluations_ = 0;
  int reconnects_in_a_row_ = 0;
  int64_t next_checkpoint_step_;
  // The last checkpoint: its number and what it counted.
  int64_t checkpoints_ = 0;
  int64_t checkpointed_steps_ = -1;
  int64_t checkpointed_episodes_ = -1;
  int64_t checkpointed_evaluations_ = -1;
};

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_TRAINING_BOOKKEEPING_H_
