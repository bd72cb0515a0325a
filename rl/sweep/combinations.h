// The figures of each combination of a sweep, over its seeds, that the heatmaps and the summary
// show, and DIR/combinations.csv and DIR/baseline.csv, which scripts/plot_sweep.py draws.
//
// For one run, over the episodes of its final evaluation: the maximum and the mean return. For
// a combination: each averaged over its finished seeds (failed runs left out; no figure when
// none finished). Divided by the baseline: the maximum by the baseline's maximum and the mean
// by its mean, over the same episodes (no figure when the baseline's is 0).
#ifndef GYMRPC_RL_SWEEP_COMBINATIONS_H_
#define GYMRPC_RL_SWEEP_COMBINATIONS_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "rl/sweep/baseline.h"
#include "rl/sweep/grid.h"
#include "rl/sweep/runs_csv.h"
#include "rl/sweep/sweep_plan.h"

namespace gymrpc::sweep {

struct CombinationFigures {
  std::vector<std::string> values;
  int64_t finished = 0;
  int64_t failed = 0;
  std::optional<double> eval_max_return;
  std::optional<double> eval_mean_return;
};

// One per combination of `grid`, in its order, from the records of the planned runs (a run
// without a record counts as neither finished nor failed).
std::vector<CombinationFigures> FiguresOfCombinations(
    const Grid& grid, const std::vector<PlannedRun>& runs,
    const std::map<std::string, RunRecord>& records);

// `figure` / `baseline_figure`, or nothing.
std::optional<double> Ratio(std::optional<double> figure, double baseline_figure);

// The combination with the largest mean return (the first of equals); nullopt when none
// finished.
std::optional<size_t> BestCombination(const std::vector<CombinationFigures>& combinations);

// combinations.csv: a column per swept hyperparameter, then finished, failed, eval_max_return,
// eval_mean_return and, with a baseline, eval_max_return_ratio and eval_mean_return_ratio (an
// empty field where there is no figure).
absl::Status WriteCombinationsFile(const std::string& path, const Grid& grid,
                                   const std::vector<CombinationFigures>& combinations,
                                   const Baseline* baseline);

// baseline.csv: one row, baseline (its name), episodes, eval_mean_return, eval_max_return,
// eval_min_return, eval_std_return.
absl::Status WriteBaselineFile(const std::string& path, const Baseline& baseline);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_COMBINATIONS_H_
