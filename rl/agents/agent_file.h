// AgentFile: the file format of the neural agents (DQN, DDPG, TD3, SAC), shared by all so that
// each refuses the others' files with a clear message.
#ifndef GYMRPC_RL_AGENTS_AGENT_FILE_H_
#define GYMRPC_RL_AGENTS_AGENT_FILE_H_

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace gymrpc::agents {

// The file format of the neural agents (DQN, DDPG, TD3, SAC): a text header of "key value" lines,
// the first "gymrpc-agent 1" and one of them "kind NAME", ended by "end", then each network as a
// line with its byte count followed by nn::SerializeMlp bytes (nn/mlp_file.h).
struct AgentFile {
  std::map<std::string, std::string> fields;  // includes "kind"
  std::vector<std::string> networks;

  // Written atomically (common/atomic_file.h): a failed save leaves the old file whole.
  absl::Status Save(const std::string& path) const;
  // NotFound / DataLoss with the path; then InvalidArgument when the kind is not `kind` or a
  // field of `expected` differs (naming both values).
  static absl::StatusOr<AgentFile> Load(const std::string& path, const std::string& kind,
                                        const std::map<std::string, std::string>& expected,
                                        size_t num_networks);
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_AGENT_FILE_H_
