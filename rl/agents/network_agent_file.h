// Saving and loading the neural agents (DQN, DDPG, TD3, SAC) as agent files (agent_file.h): the
// step count and networks every one of them writes, and a Load that changes nothing of the
// agent until the whole file has been read and checked.
#ifndef GYMRPC_RL_AGENTS_NETWORK_AGENT_FILE_H_
#define GYMRPC_RL_AGENTS_NETWORK_AGENT_FILE_H_

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "rl/agents/agent_file.h"
#include "rl/nn/mlp.h"

namespace gymrpc::agents {

// Writes an agent file of `kind` with `fields`, "steps" and `networks`, in order.
absl::Status SaveNetworkAgent(const std::string& path, const std::string& kind,
                              std::map<std::string, std::string> fields, int64_t steps,
                              const std::vector<const nn::Mlp*>& networks);

// What LoadNetworkAgent read: the file (its fields), the step count and the networks.
struct LoadedNetworkAgent {
  AgentFile file;
  int64_t steps = 0;
  std::vector<nn::Mlp> networks;
};

// A network the file must hold, by the name errors use ("actor"), and the agent's network of
// that shape it is read into a copy of.
using ExpectedNetwork = std::pair<std::string, const nn::Mlp*>;

// Reads an agent file of `kind` whose fields match `expected` (AgentFile::Load's errors), with a
// "steps" field (DataLoss otherwise) and one network per entry of `networks`, each deserialized
// into a copy of the given network (InvalidArgument naming it for another shape).
absl::StatusOr<LoadedNetworkAgent> LoadNetworkAgent(
    const std::string& path, const std::string& kind,
    const std::map<std::string, std::string>& expected,
    const std::vector<ExpectedNetwork>& networks);

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_NETWORK_AGENT_FILE_H_
