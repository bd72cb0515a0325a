#include "rl/agents/make_agent.h"

#include <functional>
#include <map>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/status_macros.h"
#include "rl/agents/ddpg.h"
#include "rl/agents/dqn.h"
#include "rl/agents/q_learning.h"
#include "rl/agents/sac.h"
#include "rl/agents/sarsa.h"
#include "rl/agents/td3.h"

namespace gymrpc::agents {
namespace {

using Factory = std::function<absl::StatusOr<std::unique_ptr<Agent>>(const Space&, const Space&,
                                                                     Hyperparameters&, uint64_t)>;

// Wraps T::Make, whose result is a unique_ptr<T>, into a Factory.
template <typename T>
Factory FactoryOf() {
  return [](const Space& observation_space, const Space& action_space,
            Hyperparameters& hyperparameters,
            uint64_t seed) -> absl::StatusOr<std::unique_ptr<Agent>> {
    ASSIGN_OR_RETURN(std::unique_ptr<T> agent,
                     T::Make(observation_space, action_space, hyperparameters, seed));
    return std::unique_ptr<Agent>(std::move(agent));
  };
}

const std::map<std::string, Factory>& Factories() {
  static const auto* factories = new std::map<std::string, Factory>{
      {"ddpg", FactoryOf<DdpgAgent>()},
      {"dqn", FactoryOf<DqnAgent>()},
      {"q_learning", FactoryOf<QLearningAgent>()},
      {"sac", FactoryOf<SacAgent>()},
      {"sarsa", FactoryOf<SarsaAgent>()},
      {"td3", FactoryOf<Td3Agent>()},
  };
  return *factories;
}

}  // namespace

std::vector<std::string> AgentNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : Factories()) names.push_back(name);
  return names;
}

absl::StatusOr<std::unique_ptr<Agent>> MakeAgent(const std::string& name,
                                                 const Space& observation_space,
                                                 const Space& action_space,
                                                 Hyperparameters& hyperparameters, uint64_t seed) {
  auto it = Factories().find(name);
  if (it == Factories().end()) {
    return absl::NotFoundError(
        absl::StrCat("unknown agent '", name, "'; agents: ", absl::StrJoin(AgentNames(), ", ")));
  }
  ASSIGN_OR_RETURN(std::unique_ptr<Agent> agent,
                   it->second(observation_space, action_space, hyperparameters, seed));
  RETURN_IF_ERROR(hyperparameters.Finish());
  return agent;
}

}  // namespace gymrpc::agents
