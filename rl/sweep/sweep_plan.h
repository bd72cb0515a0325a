// PlanRuns: the plan of a sweep, its runs: every combination of the grid times every seed. A run is
// named after what it runs ("epsilon_decay=0.001,learning_rate_decay=0.0001,seed=0"): the name is
// its directory under DIR/runs/ and its key in DIR/runs.csv, so it stays the same when the grid
// grows or shrinks around it, and a resumed sweep finds it again.
#ifndef GYMRPC_RL_SWEEP_SWEEP_PLAN_H_
#define GYMRPC_RL_SWEEP_SWEEP_PLAN_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "rl/sweep/grid.h"

namespace gymrpc::sweep {

struct PlannedRun {
  std::string name;
  // The combination's index in the grid, and its values (one per axis).
  int64_t combination = 0;
  std::vector<std::string> values;
  uint64_t seed = 0;
};

// Combination by combination (Grid's order), seeds first_seed, ..., first_seed + seeds - 1 in
// each. InvalidArgument without seeds, or when a name would be too long for a directory (over
// 200 characters); characters other than letters, digits and ._=,+- become '_' in names, and two
// runs whose names would then be one are an InvalidArgument.
absl::StatusOr<std::vector<PlannedRun>> PlanRuns(const Grid& grid, int64_t seeds,
                                                 uint64_t first_seed);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_SWEEP_PLAN_H_
