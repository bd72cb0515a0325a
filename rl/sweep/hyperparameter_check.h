// CheckHyperparameters: a sweep's hyperparameter names, checked before any run starts. The
// agent is made (in-process, without training: cheap) for every combination on the
// environment's spaces, so a name in --grid or among the fixed flags that the agent reads for
// no combination — a typo, or another agent's name — is an error that lists the names it reads.
// Which names an agent reads can depend on values (an exploration's own flags), hence every
// combination.
#ifndef GYMRPC_RL_SWEEP_HYPERPARAMETER_CHECK_H_
#define GYMRPC_RL_SWEEP_HYPERPARAMETER_CHECK_H_

#include <cstdint>
#include <set>
#include <string>

#include "absl/status/statusor.h"
#include "common/space.h"
#include "rl/sweep/grid.h"
#include "rl/train/training_settings.h"

namespace gymrpc::sweep {

// `fixed` are the hyperparameter flags given beside the grid. Returns the first
// combination whose agent could be made. InvalidArgument for an unknown name, or when no
// combination makes an agent (with the first combination's error); NotFound for an unknown agent.
absl::StatusOr<int64_t> CheckHyperparameters(const train::TrainingSettings& sweep, const Grid& grid,
                                             const std::set<std::string>& fixed,
                                             const Space& observation_space,
                                             const Space& action_space);

}  // namespace gymrpc::sweep

#endif  // GYMRPC_RL_SWEEP_HYPERPARAMETER_CHECK_H_
