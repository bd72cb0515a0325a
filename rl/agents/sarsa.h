// SARSA: tabular on-policy TD control. Everything but the update is Q-learning's
// (q_learning.h: hyperparameters, schedules, discretizer, metrics, save and load):
//   Q(s, a) += learning_rate * (target - Q(s, a)),
//   target = r                          if the step terminated the MDP,
//            r + discount * Q(s', a')   otherwise (also when truncated),
// where a' is the action the agent then takes in s', drawn with the current exploration —
// not the greedy max that Q-learning bootstraps from.
//
// With the Act / Observe interface the agent picks a' itself: Observe draws a' for
// next_observation (before updating Q(s, a), as in Sutton and Barto), uses it in the target and
// keeps it; the next Act(observation, explore = true) whose observation maps to that state
// returns it instead of drawing again. So the action SARSA learns from is the action it takes.
// The kept action is dropped when the episode ends (terminated, truncated, or EndEpisode) or
// when the next Act is for another state; Act with explore = false (evaluation) neither uses
// nor drops it.
//
// Taxi-v3: --learning_rate=0.2 --discount=0.99 (default epsilon decay) reaches a greedy
// 100-episode mean of 7.5 after 1900 to 2350 episodes (seeds 0-4,
// tests/unit/tabular_agents_test.cc); a large learning rate (0.5) learns the noisy on-policy
// targets poorly.
#ifndef GYMRPC_RL_AGENTS_SARSA_H_
#define GYMRPC_RL_AGENTS_SARSA_H_

#include <cstdint>
#include <memory>
#include <optional>

#include "absl/status/statusor.h"
#include "common/space.h"
#include "common/tensor.h"
#include "rl/agents/agent.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/q_learning.h"

namespace gymrpc::agents {

class SarsaAgent final : public TabularAgent {
 public:
  static absl::StatusOr<std::unique_ptr<SarsaAgent>> Make(const Space& observation_space,
                                                          const Space& action_space,
                                                          Hyperparameters& hyperparameters,
                                                          uint64_t seed);
  static absl::StatusOr<std::unique_ptr<SarsaAgent>> Make(const Space& observation_space,
                                                          const Space& action_space,
                                                          const TabularConfig& config,
                                                          uint64_t seed);

  Tensor Act(const Tensor& observation, bool explore) override;
  void Observe(const Experience& experience) override;
  // Its update needs the next action, chosen by the Act after the step.
  bool LearnsFromInterleavedSteps() const override { return false; }
  void EndEpisode() override;

 private:
  using TabularAgent::TabularAgent;

  struct NextAction {
    int64_t state = 0;
    int64_t action = 0;
  };
  // a' of the last Observe, for the next Act.
  std::optional<NextAction> next_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_SARSA_H_
