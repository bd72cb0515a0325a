// SweepFlags: gymrpc-sweep's command line: the run settings it shares with gymrpc-train
// (train/training_settings.h, train/connection_flags.h), the grid, seeds and runs, and its own
// flags.
#ifndef GYMRPC_RL_SWEEP_SWEEP_FLAGS_H_
#define GYMRPC_RL_SWEEP_SWEEP_FLAGS_H_

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client_cpp/channel.h"
#include "rl/sweep/grid.h"
#include "rl/sweep/sweep_plan.h"
#include "rl/train/command_line.h"
#include "rl/train/training_settings.h"

namespace gymrpc::sweep {

extern const char kSweepUsage[];

struct SweepFlags {
  // What every run shares; a run adds its grid values, seed and directory (SettingsOfRun).
  train::TrainingSettings settings;
  std::string env_kwargs;  // As --env_kwargs gave them, for the summary.
  Grid grid;
  int64_t seeds = 1;
  std::vector<PlannedRun> runs;
  // The hyperparameter flags given beside the grid.
  std::set<std::string> fixed;
  std::string out;
  std::vector<std::string> servers;
  client::ChannelOptions channel_options;
  int parallel = 1;
  // "pid", a policy's path, or empty.
  std::string baseline;
  bool show_progress = false;
  // Draw the heatmaps with `python` `plot_script` DIR.
  bool plot = true;
  std::string python;
  std::string plot_script;
  // DIR/settings.txt's lines (sweep_directory.h): what every run shares, which a resumed sweep
  // must share too. The grid's values, the seeds, servers, parallelism and baseline may change
  // between invocations (a run's name says its values and seed); the grid's names may not
  // (they are runs.csv's columns).
  std::vector<std::string> settings_lines;
};

// The flags' errors (InvalidArgument naming the flag; FailedPrecondition for --resume without
// a sweep in --out), before anything is connected to. `default_python` and
// `default_plot_script` are what --python and --plot_script default to.
absl::StatusOr<SweepFlags> ParseSweepFlags(int argc, char** argv, const std::string& default_python,
                                           const std::string& default_plot_script);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_SWEEP_FLAGS_H_
