// MakeAgent: an agent by name ("q_learning", "sarsa", ...), for the spaces of an environment,
// configured from named hyperparameters. The one place the command-line tools learn which
// agents exist.
#ifndef GYMRPC_RL_AGENTS_MAKE_AGENT_H_
#define GYMRPC_RL_AGENTS_MAKE_AGENT_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/space.h"
#include "rl/agents/agent.h"
#include "rl/agents/hyperparameters.h"

namespace gymrpc::agents {

// The names MakeAgent knows.
std::vector<std::string> AgentNames();

// NotFound naming the known agents for an unknown name; InvalidArgument for spaces the agent
// cannot handle or bad hyperparameters (after which `hyperparameters.Finish()` is checked).
absl::StatusOr<std::unique_ptr<Agent>> MakeAgent(const std::string& name,
                                                 const Space& observation_space,
                                                 const Space& action_space,
                                                 Hyperparameters& hyperparameters, uint64_t seed);

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_MAKE_AGENT_H_
