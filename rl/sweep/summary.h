// DIR/summary.md: a sweep in a page of Markdown: what ran (command, environment, agent, grid,
// budget, baseline), how many runs finished or failed (each failure with its error), the best
// combination, the combinations best first, and the heatmaps.
#ifndef GYMRPC_RL_SWEEP_SUMMARY_H_
#define GYMRPC_RL_SWEEP_SUMMARY_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "rl/sweep/baseline.h"
#include "rl/sweep/combinations.h"
#include "rl/sweep/grid.h"
#include "rl/sweep/runs_csv.h"

namespace gymrpc::sweep {

struct SweepReport {
  std::string command;
  std::string env_id;
  std::string env_kwargs;  // As --env_kwargs gave them.
  std::string agent;
  // Every hyperparameter given or tuned that the grid does not sweep.
  std::map<std::string, std::string> fixed_hyperparameters;
  std::string budget;  // "1000 episodes", "50000 steps".
  int eval_episodes = 0;
  uint64_t final_eval_seed = 0;
  int64_t seeds = 0;
  uint64_t first_seed = 0;
  std::vector<CombinationFigures> combinations;
  std::vector<RunRecord> failures;
  const Baseline* baseline = nullptr;
  // PNG files in DIR, by name.
  std::vector<std::string> heatmaps;
  // This invocation: the runs it trained, those DIR already held, and its wall time.
  int64_t ran = 0;
  int64_t already_finished = 0;
  double wall_seconds = 0.0;
};

// The summary's Markdown.
std::string SummaryMarkdown(const Grid& grid, const SweepReport& report);

// The best combination in one line ("epsilon_decay=0.01 learning_rate_decay=0.001: mean
// evaluation return 512.3, max 640 (3 seeds)"), or a line saying no run finished.
std::string BestCombinationLine(const Grid& grid, const SweepReport& report);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_SUMMARY_H_
