#include "rl/sweep/combinations.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/atomic_file.h"
#include "rl/sweep/csv_fields.h"
#include "rl/sweep/evaluation_file.h"

namespace gymrpc::sweep {
namespace {

std::string Number(double value) { return absl::StrFormat("%.10g", value); }
std::string Number(std::optional<double> value) { return value ? Number(*value) : ""; }

}  // namespace

std::vector<CombinationFigures> FiguresOfCombinations(
    const Grid& grid, const std::vector<PlannedRun>& runs,
    const std::map<std::string, RunRecord>& records) {
  std::vector<CombinationFigures> combinations(static_cast<size_t>(grid.size()));
  std::vector<double> max_sums(combinations.size(), 0.0);
  std::vector<double> mean_sums(combinations.size(), 0.0);
  for (const PlannedRun& run : runs) {
    const auto c = static_cast<size_t>(run.combination);
    combinations[c].values = run.values;
    auto it = records.find(run.name);
    if (it == records.end()) continue;
    if (!it->second.ok) {
      ++combinations[c].failed;
      continue;
    }
    ++combinations[c].finished;
    max_sums[c] += it->second.eval_max_return;
    mean_sums[c] += it->second.eval_mean_return;
  }
  for (size_t c = 0; c < combinations.size(); ++c) {
    if (combinations[c].finished == 0) continue;
    const auto n = static_cast<double>(combinations[c].finished);
    combinations[c].eval_max_return = max_sums[c] / n;
    combinations[c].eval_mean_return = mean_sums[c] / n;
  }
  return combinations;
}

std::optional<double> Ratio(std::optional<double> figure, double baseline_figure) {
  if (!figure || baseline_figure == 0.0) return std::nullopt;
  return *figure / baseline_figure;
}

std::optional<size_t> BestCombination(const std::vector<CombinationFigures>& combinations) {
  std::optional<size_t> best;
  for (size_t c = 0; c < combinations.size(); ++c) {
    if (!combinations[c].eval_mean_return) continue;
    if (!best || *combinations[c].eval_mean_return > *combinations[*best].eval_mean_return) {
      best = c;
    }
  }
  return best;
}

absl::Status WriteCombinationsFile(const std::string& path, const Grid& grid,
                                   const std::vector<CombinationFigures>& combinations,
                                   const Baseline* baseline) {
  std::vector<std::string> header;
  for (const GridAxis& axis : grid.axes()) header.push_back(axis.name);
  header.insert(header.end(), {"finished", "failed", "eval_max_return", "eval_mean_return"});
  if (baseline) header.insert(header.end(), {"eval_max_return_ratio", "eval_mean_return_ratio"});
  std::string text = JoinCsvFields(header) + "\n";
  for (const CombinationFigures& combination : combinations) {
    std::vector<std::string> row = combination.values;
    row.insert(row.end(),
               {absl::StrCat(combination.finished), absl::StrCat(combination.failed),
                Number(combination.eval_max_return), Number(combination.eval_mean_return)});
    if (baseline) {
      row.push_back(Number(Ratio(combination.eval_max_return, baseline->max_return)));
      row.push_back(Number(Ratio(combination.eval_mean_return, baseline->evaluation.mean_return)));
    }
    text += JoinCsvFields(row) + "\n";
  }
  return WriteFileAtomically(path, text);
}

absl::Status WriteBaselineFile(const std::string& path, const Baseline& baseline) {
  const train::Evaluation& evaluation = baseline.evaluation;
  return WriteFileAtomically(
      path,
      absl::StrCat("baseline,episodes,eval_mean_return,eval_max_return,eval_min_return,"
                   "eval_std_return\n",
                   JoinCsvFields({baseline.name, absl::StrCat(evaluation.returns.size()),
                                  Number(evaluation.mean_return), Number(baseline.max_return),
                                  Number(MinReturn(evaluation)), Number(evaluation.std_return)}),
                   "\n"));
}

}  // namespace gymrpc::sweep
