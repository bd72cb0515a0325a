#include "rl/agents/network_agent_file.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/nn/mlp_file.h"

namespace gymrpc::agents {

absl::Status SaveNetworkAgent(const std::string& path, const std::string& kind,
                              std::map<std::string, std::string> fields, int64_t steps,
                              const std::vector<const nn::Mlp*>& networks) {
  AgentFile file;
  file.fields = std::move(fields);
  file.fields["kind"] = kind;
  file.fields["steps"] = absl::StrCat(steps);
  for (const nn::Mlp* network : networks) file.networks.push_back(nn::SerializeMlp(*network));
  return file.Save(path);
}

absl::StatusOr<LoadedNetworkAgent> LoadNetworkAgent(
    const std::string& path, const std::string& kind,
    const std::map<std::string, std::string>& expected,
    const std::vector<ExpectedNetwork>& networks) {
  LoadedNetworkAgent loaded;
  ASSIGN_OR_RETURN(loaded.file, AgentFile::Load(path, kind, expected, networks.size()));
  if (!absl::SimpleAtoi(loaded.file.fields["steps"], &loaded.steps) || loaded.steps < 0) {
    return absl::DataLossError(absl::StrCat("agent file ", path, ": bad steps"));
  }
  loaded.networks.reserve(networks.size());
  for (size_t i = 0; i < networks.size(); ++i) {
    const auto& [name, shape] = networks[i];
    nn::Mlp network = *shape;
    if (absl::Status status = nn::DeserializeMlp(loaded.file.networks[i], &network); !status.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("agent file ", path, ": ", name, ": ", status.message()));
    }
    loaded.networks.push_back(std::move(network));
  }
  return loaded;
}

}  // namespace gymrpc::agents
