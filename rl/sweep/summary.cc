#include "rl/sweep/summary.h"

#include <algorithm>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "rl/sweep/sweep_progress.h"

namespace gymrpc::sweep {
namespace {

// Summary tables stop after this many combinations (combinations.csv has them all).
constexpr size_t kMaxTableRows = 30;

std::string Figure(std::optional<double> value) {
  return value ? absl::StrFormat("%.4g", *value) : "–";
}

std::string Values(const Grid& grid, const CombinationFigures& combination) {
  std::vector<std::string> parts;
  for (size_t i = 0; i < grid.axes().size(); ++i) {
    parts.push_back(absl::StrCat(grid.axes()[i].name, "=", combination.values[i]));
  }
  return parts.empty() ? "the fixed settings" : absl::StrJoin(parts, " ");
}

std::string GridLine(const Grid& grid, const SweepReport& report) {
  std::vector<std::string> axes;
  for (const GridAxis& axis : grid.axes()) {
    axes.push_back(absl::StrCat("`", axis.name, "` (", absl::StrJoin(axis.values, ", "), ")"));
  }
  const int64_t runs = grid.size() * report.seeds;
  return absl::StrCat(
      axes.empty() ? "no swept hyperparameter" : absl::StrJoin(axes, " × "), ": ", grid.size(),
      " combinations × ", report.seeds, report.seeds == 1 ? " seed (" : " seeds (",
      report.first_seed,
      report.seeds > 1 ? absl::StrCat("–", report.first_seed + report.seeds - 1) : "", ") = ", runs,
      " runs");
}

}  // namespace

std::string BestCombinationLine(const Grid& grid, const SweepReport& report) {
  const std::optional<size_t> best = BestCombination(report.combinations);
  if (!best) return "no run finished";
  const CombinationFigures& combination = report.combinations[*best];
  std::string line = absl::StrCat(Values(grid, combination), ": mean evaluation return ",
                                  Figure(combination.eval_mean_return), ", max ",
                                  Figure(combination.eval_max_return), " (", combination.finished,
                                  combination.finished == 1 ? " seed)" : " seeds)");
  if (report.baseline) {
    absl::StrAppend(&line, "; baseline ", report.baseline->name, ": mean ",
                    Figure(report.baseline->evaluation.mean_return), ", max ",
                    Figure(report.baseline->max_return));
  }
  return line;
}

std::string SummaryMarkdown(const Grid& grid, const SweepReport& report) {
  const Baseline* baseline = report.baseline;
  std::string md = absl::StrCat("# Sweep: ", report.agent, " on ", report.env_id, "\n\n```\n",
                                report.command, "\n```\n\n");
  absl::StrAppend(
      &md, "- environment: ", report.env_id,
      report.env_kwargs.empty() ? "" : absl::StrCat(", kwargs `", report.env_kwargs, "`"), "\n");
  std::vector<std::string> fixed;
  for (const auto& [name, value] : report.fixed_hyperparameters) {
    fixed.push_back(absl::StrCat(name, "=", value));
  }
  absl::StrAppend(&md, "- agent: ", report.agent,
                  fixed.empty() ? "" : absl::StrCat(", with `", absl::StrJoin(fixed, " "), "`"),
                  " (the rest at their defaults)\n");
  absl::StrAppend(&md, "- grid: ", GridLine(grid, report), "\n");
  absl::StrAppend(&md, "- each run: ", report.budget, ", then its kept policy evaluated on ",
                  report.eval_episodes, " episodes (seeds ", report.final_eval_seed, "–",
                  report.final_eval_seed + static_cast<uint64_t>(report.eval_episodes) - 1, ")\n");
  int64_t finished = 0;
  for (const CombinationFigures& c : report.combinations) finished += c.finished;
  absl::StrAppend(&md, "- runs: ", finished, " finished, ", report.failures.size(),
                  " failed; this invocation ran ", report.ran, " (", report.already_finished,
                  " had finished before) in ", FormatDuration(report.wall_seconds), "\n");
  if (baseline) {
    absl::StrAppend(&md, "- baseline `", baseline->name, "`: mean return ",
                    Figure(baseline->evaluation.mean_return), ", max ",
                    Figure(baseline->max_return), " over the same ",
                    baseline->evaluation.returns.size(), " episodes\n");
  }
  absl::StrAppend(&md,
                  "\nFigures per combination: the maximum and the mean return over the episodes "
                  "of each run's final evaluation, averaged over its finished seeds",
                  baseline ? "; divided by the baseline's maximum and mean" : "", ".\n");

  absl::StrAppend(&md, "\n## Best combination\n\n", BestCombinationLine(grid, report), "\n");

  std::vector<size_t> order(report.combinations.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const auto& x = report.combinations[a].eval_mean_return;
    const auto& y = report.combinations[b].eval_mean_return;
    return x && (!y || *x > *y);
  });
  absl::StrAppend(&md, "\n## Combinations, best mean first\n\n|");
  for (const GridAxis& axis : grid.axes()) absl::StrAppend(&md, " ", axis.name, " |");
  absl::StrAppend(&md, " finished | failed | max | mean |",
                  baseline ? " max / baseline | mean / baseline |" : "", "\n|");
  const size_t columns = grid.axes().size() + 4 + (baseline ? 2 : 0);
  for (size_t i = 0; i < columns; ++i) absl::StrAppend(&md, "---|");
  absl::StrAppend(&md, "\n");
  for (size_t row = 0; row < std::min(order.size(), kMaxTableRows); ++row) {
    const CombinationFigures& c = report.combinations[order[row]];
    absl::StrAppend(&md, "|");
    for (const std::string& value : c.values) absl::StrAppend(&md, " ", value, " |");
    absl::StrAppend(&md, " ", c.finished, " | ", c.failed, " | ", Figure(c.eval_max_return), " | ",
                    Figure(c.eval_mean_return), " |");
    if (baseline) {
      absl::StrAppend(&md, " ", Figure(Ratio(c.eval_max_return, baseline->max_return)), " | ",
                      Figure(Ratio(c.eval_mean_return, baseline->evaluation.mean_return)), " |");
    }
    absl::StrAppend(&md, "\n");
  }
  if (order.size() > kMaxTableRows) {
    absl::StrAppend(&md, "\n(", order.size() - kMaxTableRows, " more in combinations.csv)\n");
  }

  if (!report.failures.empty()) {
    absl::StrAppend(&md, "\n## Failed runs\n\n");
    for (const RunRecord& failure : report.failures) {
      absl::StrAppend(&md, "- `", failure.run, "` (on ", failure.server, "): ", failure.message,
                      "\n");
    }
  }
  if (!report.heatmaps.empty()) {
    absl::StrAppend(&md, "\n## Heatmaps\n\n");
    for (const std::string& png : report.heatmaps) {
      absl::StrAppend(&md, "![", png, "](", png, ")\n\n");
    }
  }
  return md;
}

}  // namespace gymrpc::sweep
