#include "rl/sweep/sweep_plan.h"

#include <cctype>
#include <set>

#include "absl/strings/str_cat.h"

namespace gymrpc::sweep {
namespace {

constexpr size_t kMaxNameLength = 200;

std::string SafeForAPath(const std::string& text) {
  std::string safe = text;
  for (char& c : safe) {
    const bool allowed = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' ||
                         c == '=' || c == ',' || c == '+' || c == '-';
    if (!allowed) c = '_';
  }
  return safe;
}

}  // namespace

absl::StatusOr<std::vector<PlannedRun>> PlanRuns(const Grid& grid, int64_t seeds,
                                                 uint64_t first_seed) {
  if (seeds < 1) return absl::InvalidArgumentError("--seeds must be at least 1");
  std::vector<PlannedRun> runs;
  std::set<std::string> names;
  for (int64_t combination = 0; combination < grid.size(); ++combination) {
    const std::vector<std::string> values = grid.Combination(combination);
    std::string prefix;
    for (size_t i = 0; i < values.size(); ++i) {
      absl::StrAppend(&prefix, grid.axes()[i].name, "=", values[i], ",");
    }
    for (int64_t s = 0; s < seeds; ++s) {
      const uint64_t seed = first_seed + static_cast<uint64_t>(s);
      PlannedRun run{.name = SafeForAPath(absl::StrCat(prefix, "seed=", seed)),
                     .combination = combination,
                     .values = values,
                     .seed = seed};
      if (run.name.size() > kMaxNameLength) {
        return absl::InvalidArgumentError(absl::StrCat("the run name ", run.name, " is over ",
                                                       kMaxNameLength, " characters long"));
      }
      if (!names.insert(run.name).second) {
        return absl::InvalidArgumentError(
            absl::StrCat("two runs would both be named ", run.name,
                         " (characters other than letters, digits and ._=,+- become '_')"));
      }
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

}  // namespace gymrpc::sweep
