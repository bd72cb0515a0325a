// TunedHyperparameters: the settings with which gymrpc's agents reach the results in the
// README, per agent and environment (as rl-baselines3-zoo's hyperparams/*.yml do for
// Stable-Baselines3). The learning tests, the examples, the benchmarks and gymrpc-train
// (--tuned) read them from here, so a result and the command that reproduces it cannot drift
// apart. Values are gymrpc-train flag values; given flags override them.
#ifndef GYMRPC_RL_AGENTS_TUNED_HYPERPARAMETERS_H_
#define GYMRPC_RL_AGENTS_TUNED_HYPERPARAMETERS_H_

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace gymrpc::agents {

// The tuned settings of `agent` on `env_id`; NotFound (listing the pairs that have some) for
// a pair without.
absl::StatusOr<std::map<std::string, std::string>> TunedHyperparameters(absl::string_view agent,
                                                                        absl::string_view env_id);

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_TUNED_HYPERPARAMETERS_H_
