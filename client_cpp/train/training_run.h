// TrainingRun: the bookkeeping that Train and TrainVector share: the budget, the per-episode
// log and progress line, the periodic evaluations that keep the best policy (and may stop the
// run early), and the final evaluation of the kept policy. The loops only step environments
// and show the agent its experience.
#ifndef GYMRPC_CLIENT_CPP_TRAIN_TRAINING_RUN_H_
#define GYMRPC_CLIENT_CPP_TRAIN_TRAINING_RUN_H_

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/agents/agent.h"
#include "client_cpp/env.h"
#include "client_cpp/train/csv_writer.h"
#include "client_cpp/train/loop.h"
#include "client_cpp/train/progress_line.h"

namespace gymrpc::train {

class TrainingRun {
 public:
  // InvalidArgument without a budget; the logs' errors when they cannot be opened.
  static absl::StatusOr<std::unique_ptr<TrainingRun>> Start(client::Env& eval_env,
                                                            agents::Agent& agent,
                                                            const LoopOptions& options);
  ~TrainingRun();

  // Neither budget is spent and no evaluation stopped the run.
  bool BudgetLeft() const;
  // The step budget is spent, or an evaluation stopped the run: end the episode now.
  bool MustStopNow() const;
  // Counts one environment step, evaluating when the step schedule says so.
  absl::Status CountStep();
  // Counts one finished (or cut) training episode: tells the agent, logs it, and evaluates
  // when the episode schedule says so.
  absl::Status EndEpisode(double episode_return, int64_t length, bool terminated);
  // Saves the last policy, restores the best evaluated one and evaluates it on fresh seeds.
  absl::StatusOr<TrainingResult> Finish();

 private:
  class RunDirectory;
  TrainingRun(client::Env& eval_env, agents::Agent& agent, const LoopOptions& options,
              std::unique_ptr<RunDirectory> directory);
  absl::Status EvaluateAndKeepBest();

  client::Env& eval_env_;
  agents::Agent& agent_;
  const LoopOptions options_;
  std::unique_ptr<RunDirectory> directory_;
  std::unique_ptr<CsvWriter> episodes_csv_;
  std::unique_ptr<CsvWriter> eval_csv_;
  std::vector<std::string> metric_names_;
  TrainingResult result_;
  ProgressLine progress_;
  std::deque<double> recent_;
  std::chrono::steady_clock::time_point start_;
  bool has_best_ = false;
  int64_t next_eval_step_;
};

}  // namespace gymrpc::train

#endif  // GYMRPC_CLIENT_CPP_TRAIN_TRAINING_RUN_H_
