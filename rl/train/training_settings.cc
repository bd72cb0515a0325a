#include "rl/train/training_settings.h"

#include <chrono>
#include <cmath>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/status_macros.h"
#include "rl/agents/make_agent.h"
#include "rl/agents/tuned_hyperparameters.h"
#include "rl/train/kwargs_flag.h"
#include "rl/train/tuned_loop_settings.h"

namespace gymrpc::train {
namespace {

// More frames than any control task needs; it bounds what a typo can cost.
constexpr int64_t kMaxFrameStack = 1000;
// The server's default --max_vector_copies.
constexpr int64_t kMaxNumEnvs = 1024;

}  // namespace

void SetDefaultEvaluationCadence(LoopOptions& loop) {
  const auto every = [](int64_t budget) {
    return (budget + kDefaultEvaluations - 1) / kDefaultEvaluations;  // At most that many.
  };
  if (loop.max_steps > 0) {
    loop.eval_every_steps = every(loop.max_steps);
  } else if (loop.max_episodes > 0) {
    loop.eval_every_episodes = every(loop.max_episodes);
  }
}

std::set<std::string> TrainingFlagNames() {
  return {"env",
          "env_kwargs",
          "max_episode_steps",
          "reconnect_seconds",
          "frame_stack",
          "num_envs",
          "agent",
          "tuned",
          "seed",
          "steps",
          "episodes",
          "eval_every",
          "eval_episodes",
          "stop_at_eval_return",
          "checkpoint_every"};
}

absl::StatusOr<TrainingSettings> TrainingSettingsFromFlags(const CommandLine& flags,
                                                           bool needs_agent) {
  TrainingSettings settings;
  settings.env_id = flags.Get("env");
  settings.agent = flags.Get("agent");
  if (settings.env_id.empty() || (needs_agent && settings.agent.empty())) {
    return absl::InvalidArgumentError(absl::StrCat("--env and --agent are required (agents: ",
                                                   absl::StrJoin(agents::AgentNames(), ", "), ")"));
  }
  ASSIGN_OR_RETURN(settings.env_kwargs, ParseKwargsFlag(flags.Get("env_kwargs")));
  ASSIGN_OR_RETURN(const int64_t max_episode_steps, flags.GetInt("max_episode_steps", 0));
  if (max_episode_steps > 0) {
    settings.make_options.max_episode_steps = static_cast<int>(max_episode_steps);
  }
  ASSIGN_OR_RETURN(const int64_t reconnect_seconds, flags.GetInt("reconnect_seconds", 60));
  settings.make_options.reconnect.deadline = std::chrono::seconds(reconnect_seconds);
  ASSIGN_OR_RETURN(const int64_t frame_stack, flags.GetInt("frame_stack", 1));
  if (frame_stack < 1 || frame_stack > kMaxFrameStack) {
    return absl::InvalidArgumentError(
        absl::StrCat("--frame_stack must be in [1, ", kMaxFrameStack, "], got ", frame_stack));
  }
  settings.frame_stack = static_cast<int>(frame_stack);
  ASSIGN_OR_RETURN(const int64_t num_envs, flags.GetInt("num_envs", 0));
  if (num_envs < 0 || num_envs > kMaxNumEnvs) {
    return absl::InvalidArgumentError(absl::StrCat("--num_envs must be in [0, ", kMaxNumEnvs,
                                                   "] (0: one environment), got ", num_envs));
  }
  settings.num_envs = static_cast<int>(num_envs);

  settings.hyperparameters = flags.hyperparameters();
  ASSIGN_OR_RETURN(const bool tuned, flags.GetSwitch("tuned"));
  TunedLoopSettings tuned_loop;
  if (tuned) {
    ASSIGN_OR_RETURN(auto values, agents::TunedHyperparameters(settings.agent, settings.env_id));
    settings.hyperparameters.insert(values.begin(), values.end());  // Keeps the given ones.
    tuned_loop = TunedLoopSettingsOf(settings.agent, settings.env_id);
  }

  LoopOptions& loop = settings.loop;
  ASSIGN_OR_RETURN(const int64_t seed, flags.GetInt("seed", 0));
  loop.seed = static_cast<uint64_t>(seed);
  ASSIGN_OR_RETURN(loop.max_steps, flags.GetInt("steps", 0));
  ASSIGN_OR_RETURN(loop.max_episodes, flags.GetInt("episodes", 0));
  // Periodic evaluations keep the best policy, so they are on unless --eval_every=0 turns them
  // off: the flag's cadence, else --tuned's, else the default.
  ASSIGN_OR_RETURN(const int64_t eval_every, flags.GetInt("eval_every", 0));
  if (flags.Has("eval_every")) {
    (loop.max_steps > 0 ? loop.eval_every_steps : loop.eval_every_episodes) = eval_every;
  } else if (tuned_loop.eval_every_steps > 0) {
    loop.eval_every_steps = tuned_loop.eval_every_steps;
  } else {
    SetDefaultEvaluationCadence(loop);
  }
  const bool evaluating = loop.eval_every_steps > 0 || loop.eval_every_episodes > 0;
  ASSIGN_OR_RETURN(
      const int64_t eval_episodes,
      flags.GetInt("eval_episodes", tuned_loop.eval_episodes > 0 ? tuned_loop.eval_episodes : 10));
  loop.eval_episodes = static_cast<int>(eval_episodes);
  ASSIGN_OR_RETURN(loop.checkpoint_every_steps, flags.GetInt("checkpoint_every", 10'000));
  if (reconnect_seconds == 0) loop.max_reconnects_in_a_row = 0;
  if (const std::string stop = flags.Get("stop_at_eval_return"); !stop.empty()) {
    double threshold = 0.0;
    if (!absl::SimpleAtod(stop, &threshold) || !std::isfinite(threshold)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--stop_at_eval_return=", stop, ": expected a number"));
    }
    if (!evaluating) {
      return absl::InvalidArgumentError(
          "--stop_at_eval_return needs periodic evaluations, which --eval_every=0 turns off");
    }
    loop.stop_at_eval_return = threshold;
  } else if (evaluating) {
    loop.stop_at_eval_return = tuned_loop.stop_at_eval_return;
  }
  return settings;
}

}  // namespace gymrpc::train
