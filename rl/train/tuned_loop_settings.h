// TunedLoopSettings: how the runs behind the tuned results evaluated and when they stopped, per
// agent and environment: the second half of --tuned=true, beside the agent's hyperparameters
// (rl/agents/tuned_hyperparameters.h). They are the loop's settings, not the agent's, so they are
// kept apart from the hyperparameters the agents check; given flags override them.
#ifndef GYMRPC_RL_TRAIN_TUNED_LOOP_SETTINGS_H_
#define GYMRPC_RL_TRAIN_TUNED_LOOP_SETTINGS_H_

#include <cstdint>
#include <optional>

#include "absl/strings/string_view.h"

namespace gymrpc::train {

struct TunedLoopSettings {
  // Evaluate every this many steps; 0: the default cadence (training_settings.h).
  int64_t eval_every_steps = 0;
  // Episodes per evaluation; 0: the default (10).
  int eval_episodes = 0;
  // Stop once an evaluation's mean return reaches this.
  std::optional<double> stop_at_eval_return;
};

// The settings of `agent` on `env_id`; all defaults for a pair without.
TunedLoopSettings TunedLoopSettingsOf(absl::string_view agent, absl::string_view env_id);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_TUNED_LOOP_SETTINGS_H_
