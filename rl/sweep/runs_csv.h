// RunsCsv: DIR/runs.csv, one row per run of a sweep, and what lets an interrupted sweep resume.
// A row is written (and flushed) when its run ends, after the run's own files, so a row means
// the run's directory is complete. Reopening the file keeps the finished runs' rows as they were
// and drops the failed runs' rows (those runs are tried again) and a last line that a killed
// sweep left half written.
//
// Columns: run (the run's name, PlannedRun), one per swept hyperparameter, seed, status (ok or
// failed), the final evaluation of the run's kept policy (eval_mean_return, eval_max_return,
// eval_min_return, eval_std_return over its episodes, eval_mean_length), best_eval_mean_return
// and best_eval_step (the best periodic evaluation; empty without one), episodes, steps,
// reconnects, wall_seconds (this attempt's, from making the environments to the row),
// server, finished_at (UTC, ISO 8601) and message (a failed run's error).
#ifndef GYMRPC_RL_SWEEP_RUNS_CSV_H_
#define GYMRPC_RL_SWEEP_RUNS_CSV_H_

#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::sweep {

struct RunRecord {
  std::string run;
  std::vector<std::string> values;  // One per swept hyperparameter.
  uint64_t seed = 0;
  bool ok = false;
  // With ok.
  double eval_mean_return = 0.0;
  double eval_max_return = 0.0;
  double eval_min_return = 0.0;
  double eval_std_return = 0.0;
  double eval_mean_length = 0.0;
  std::optional<double> best_eval_mean_return;
  int64_t best_eval_step = -1;
  int64_t episodes = 0;
  int64_t steps = 0;
  int64_t reconnects = 0;
  // Always.
  double wall_seconds = 0.0;
  std::string server;
  std::string finished_at;
  std::string message;
};

class RunsCsv {
 public:
  // Opens (or creates) `path` for a sweep over these hyperparameters. FailedPrecondition when
  // the file's header is not this sweep's (it swept other hyperparameters); WriteFileAtomically's
  // errors when it cannot be rewritten, Unavailable when it cannot then be appended to.
  static absl::StatusOr<std::unique_ptr<RunsCsv>> Open(const std::string& path,
                                                       const std::vector<std::string>& axis_names);

  static std::vector<std::string> Columns(const std::vector<std::string>& axis_names);

  // The finished runs the file held, by name (runs of a grid since narrowed included).
  const std::map<std::string, RunRecord>& finished() const { return finished_; }
  // Failed runs' rows and broken lines dropped by Open.
  int64_t dropped_failed() const { return dropped_failed_; }
  int64_t dropped_broken() const { return dropped_broken_; }

  // Appends `record`'s row and flushes it; safe from several threads at once.
  absl::Status Append(const RunRecord& record);

 private:
  RunsCsv(std::string path, size_t num_axes) : path_(std::move(path)), num_axes_(num_axes) {}

  std::string path_;
  size_t num_axes_;
  std::map<std::string, RunRecord> finished_;
  int64_t dropped_failed_ = 0;
  int64_t dropped_broken_ = 0;
  std::mutex mu_;
  std::ofstream out_;
};

// The current time, UTC, as 2024-05-01T12:34:56Z (RunRecord::finished_at).
std::string UtcTimestamp();

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_RUNS_CSV_H_
