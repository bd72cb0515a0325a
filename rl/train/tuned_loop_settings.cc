#include "rl/train/tuned_loop_settings.h"

#include <vector>

namespace gymrpc::train {
namespace {

struct Entry {
  const char* agent;
  const char* env_id;
  TunedLoopSettings settings;
};

// The budgets of tests/integration/learning_test.cc and of docs/case_study.md's long runs.
const std::vector<Entry>& Table() {
  static const auto* table = new std::vector<Entry>{
      // SARSA's result is a greedy mean over 100 episodes.
      {"sarsa", "Taxi-v3", {.eval_episodes = 100}},
      // Stops once 10 evaluation episodes all last 500 steps: a DQN trained on may unlearn it.
      {"dqn",
       "CartPole-v1",
       {.eval_every_steps = 2500, .eval_episodes = 10, .stop_at_eval_return = 500.0}},
      {"ddpg",
       "Pendulum-v1",
       {.eval_every_steps = 2000, .eval_episodes = 10, .stop_at_eval_return = -150.0}},
      {"td3",
       "Pendulum-v1",
       {.eval_every_steps = 2000, .eval_episodes = 10, .stop_at_eval_return = -146.0}},
      {"sac",
       "Pendulum-v1",
       {.eval_every_steps = 2000, .eval_episodes = 10, .stop_at_eval_return = -146.0}},
      {"ddpg", "PendulumCart-v0", {.eval_every_steps = 3000, .eval_episodes = 5}},
      {"dqn", "ElevatorDiscrete-v0", {.eval_every_steps = 2100, .eval_episodes = 5}},
      {"ddpg", "Elevator-v0", {.eval_every_steps = 2100, .eval_episodes = 5}},
      // The 700,000-step run of docs/case_study.md: one episode every 35,000 steps.
      {"td3", "Elevator-v0", {.eval_every_steps = 35000, .eval_episodes = 1}},
  };
  return *table;
}

}  // namespace

TunedLoopSettings TunedLoopSettingsOf(absl::string_view agent, absl::string_view env_id) {
  for (const Entry& entry : Table()) {
    if (agent == entry.agent && env_id == entry.env_id) return entry.settings;
  }
  return {};
}

}  // namespace gymrpc::train
