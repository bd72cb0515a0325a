#include "rl/agents/sarsa.h"

#include <utility>

#include "common/status_macros.h"

namespace gymrpc::agents {

absl::StatusOr<std::unique_ptr<SarsaAgent>> SarsaAgent::Make(const Space& observation_space,
                                                             const Space& action_space,
                                                             Hyperparameters& hyperparameters,
                                                             uint64_t seed) {
  ASSIGN_OR_RETURN(TabularConfig config,
                   ReadTabularConfig(hyperparameters, observation_space, action_space));
  return Make(observation_space, action_space, config, seed);
}

absl::StatusOr<std::unique_ptr<SarsaAgent>> SarsaAgent::Make(const Space& observation_space,
                                                             const Space& action_space,
                                                             const TabularConfig& config,
                                                             uint64_t seed) {
  ASSIGN_OR_RETURN(Parts parts, MakeParts(observation_space, action_space, config));
  return std::unique_ptr<SarsaAgent>(
      new SarsaAgent("sarsa", observation_space, action_space, std::move(parts), config, seed));
}

Tensor SarsaAgent::Act(const Tensor& observation, bool explore) {
  if (!explore) return TabularAgent::Act(observation, explore);
  const int64_t state = discretizer().State(observation);
  int64_t action = 0;
  if (next_.has_value() && next_->state == state) {
    action = next_->action;
  } else {
    action = ExploreAction(state);
  }
  next_.reset();
  return discretizer().Action(action);
}

void SarsaAgent::Observe(const Experience& experience) {
  const Discretizer& d = discretizer();
  const int64_t state = d.State(experience.observation);
  const int64_t action = d.ActionIndex(experience.action);
  next_.reset();
  double target = experience.reward;
  if (!experience.terminated) {
    const int64_t next_state = d.State(experience.next_observation);
    const int64_t next_action = ExploreAction(next_state);
    target += discount() * table()(next_state, next_action);
    if (!experience.truncated) next_ = NextAction{next_state, next_action};
  }
  Update(state, action, target);
}

void SarsaAgent::EndEpisode() {
  next_.reset();
  TabularAgent::EndEpisode();
}

}  // namespace gymrpc::agents
