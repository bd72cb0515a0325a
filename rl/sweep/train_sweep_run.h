// TrainSweepRun: one run of a sweep, trained: the sweep's settings with the run's hyperparameter
// values, seed and directory, trained on one server (train::TrainOnServer, as gymrpc-train trains),
// its final evaluation written episode by episode, and what became of it as a RunRecord. A run
// always resumes: from the checkpoint an interrupted attempt left in its directory, or from the
// start.
#ifndef GYMRPC_RL_SWEEP_TRAIN_SWEEP_RUN_H_
#define GYMRPC_RL_SWEEP_TRAIN_SWEEP_RUN_H_

#include <grpcpp/grpcpp.h>

#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "rl/sweep/grid.h"
#include "rl/sweep/runs_csv.h"
#include "rl/sweep/sweep_plan.h"
#include "rl/train/training_settings.h"

namespace gymrpc::sweep {

// `sweep` with the run's values for the grid's hyperparameters (over fixed and tuned ones), its
// seed, and its directory as out_dir, resuming.
train::TrainingSettings SettingsOfRun(const train::TrainingSettings& sweep, const Grid& grid,
                                      const PlannedRun& run, const std::string& run_dir);

// Trains `run` with `settings` (SettingsOfRun's) on `server`; a failure of any step is the
// record's message, never an error of the sweep. `on_reconnect` is told of environments made
// again after `server` lost them.
RunRecord TrainSweepRun(const std::shared_ptr<grpc::Channel>& channel, const std::string& server,
                        train::TrainingSettings settings, const PlannedRun& run,
                        const std::function<void(const absl::Status&)>& on_reconnect);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_TRAIN_SWEEP_RUN_H_
