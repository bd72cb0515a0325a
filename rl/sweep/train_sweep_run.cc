#include "rl/sweep/train_sweep_run.h"

#include <chrono>
#include <filesystem>

#include "rl/sweep/evaluation_file.h"
#include "rl/train/training_setup.h"

namespace gymrpc::sweep {

train::TrainingSettings SettingsOfRun(const train::TrainingSettings& sweep, const Grid& grid,
                                      const PlannedRun& run, const std::string& run_dir) {
  train::TrainingSettings settings = sweep;
  for (size_t i = 0; i < grid.axes().size(); ++i) {
    settings.hyperparameters[grid.axes()[i].name] = run.values[i];
  }
  settings.loop.seed = run.seed;
  settings.loop.out_dir = run_dir;
  settings.loop.resume = true;
  settings.loop.show_progress = false;
  return settings;
}

RunRecord TrainSweepRun(const std::shared_ptr<grpc::Channel>& channel, const std::string& server,
                        train::TrainingSettings settings, const PlannedRun& run,
                        const std::function<void(const absl::Status&)>& on_reconnect) {
  const auto start = std::chrono::steady_clock::now();
  settings.loop.on_reconnect = on_reconnect;
  RunRecord record{.run = run.name, .values = run.values, .seed = run.seed, .server = server};
  absl::StatusOr<train::TrainingResult> result = train::TrainOnServer(channel, settings);
  absl::Status written = result.status();
  if (result.ok()) {
    const train::Evaluation& evaluation = result->final_evaluation;
    written = WriteEvaluationFile(
        (std::filesystem::path(settings.loop.out_dir) / "final_eval.csv").string(), evaluation,
        settings.loop.final_eval_seed);
    record.eval_mean_return = evaluation.mean_return;
    record.eval_max_return = MaxReturn(evaluation);
    record.eval_min_return = MinReturn(evaluation);
    record.eval_std_return = evaluation.std_return;
    record.eval_mean_length = evaluation.mean_length;
    if (result->best_eval_step >= 0) {
      record.best_eval_mean_return = result->best_eval_mean_return;
      record.best_eval_step = result->best_eval_step;
    }
    record.episodes = result->episodes;
    record.steps = result->steps;
    record.reconnects = result->reconnects;
  }
  record.ok = written.ok();
  if (!written.ok()) record.message = written.ToString();
  record.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record.finished_at = UtcTimestamp();
  return record;
}

}  // namespace gymrpc::sweep
