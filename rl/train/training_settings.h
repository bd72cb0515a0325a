// TrainingSettings: what gymrpc-train's flags become, the description of one training, read
// from the flags that gymrpc-train and gymrpc-sweep share: the environment (--env, --env_kwargs,
// --max_episode_steps, --reconnect_seconds, --frame_stack, --num_envs), the agent and its
// hyperparameters (--agent, --tuned and every non-tool flag), and the loop's budget, evaluations,
// seed and checkpoints (--steps, --episodes, --eval_every, --eval_episodes, --stop_at_eval_return,
// --seed, --checkpoint_every).
#ifndef GYMRPC_RL_TRAIN_TRAINING_SETTINGS_H_
#define GYMRPC_RL_TRAIN_TRAINING_SETTINGS_H_

#include <cstdint>
#include <map>
#include <set>
#include <string>

#include "absl/status/statusor.h"
#include "client_cpp/remote_env.h"
#include "common/value.h"
#include "rl/train/command_line.h"
#include "rl/train/loop_options.h"

namespace gymrpc::train {

struct TrainingSettings {
  std::string env_id;
  Struct env_kwargs;
  // The time limit override and how long a lost environment is waited for.
  client::MakeOptions make_options;
  // The agent sees the last frame_stack observations (FrameStackObservation); 1: the last one.
  int frame_stack = 1;
  // Collect from this many copies at once (TrainVector); 0: from one environment (Train).
  int num_envs = 0;
  std::string agent;
  // The given hyperparameter flags, over --tuned's values when it is set.
  std::map<std::string, std::string> hyperparameters;
  // Budget, evaluations, seed, checkpoints and reconnects; the tool sets the rest (out_dir,
  // resume, progress, ...).
  LoopOptions loop;
};

// Without --eval_every (and without --tuned's cadence), a run is evaluated this many times: often
// enough to catch a policy that is good for a while and lost again (as DQN's can be), seldom
// enough that evaluating costs a fraction of training.
inline constexpr int64_t kDefaultEvaluations = 20;

// Evaluate every ceil(budget / kDefaultEvaluations) steps with a step budget, else episodes with
// an episode budget; nothing without a budget.
void SetDefaultEvaluationCadence(LoopOptions& loop);

// The names of the flags above, for FlagNames::tool (--tuned is a switch).
std::set<std::string> TrainingFlagNames();

// Evaluations are periodic by default: --eval_every=N sets the cadence (steps with --steps,
// episodes with --episodes) and --eval_every=0 turns them off; without it, --tuned's cadence
// (tuned_loop_settings.h) or the default above. --eval_episodes and --stop_at_eval_return
// default to --tuned's when it has them; a given flag always wins.
// InvalidArgument, naming the flag, without --env or --agent, for a malformed value, or for
// --stop_at_eval_return with --eval_every=0; NotFound for --tuned on a pair without tuned
// settings. No budget is required here (gymrpc-train --load needs none).
// With needs_agent false, --agent may be left out (a tool that plays no agent).
absl::StatusOr<TrainingSettings> TrainingSettingsFromFlags(const CommandLine& flags,
                                                           bool needs_agent = true);

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_TRAINING_SETTINGS_H_
