#include "rl/agents/agent_file.h"

#include <fstream>
#include <iterator>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/atomic_file.h"

namespace gymrpc::agents {
namespace {

constexpr char kMagic[] = "gymrpc-agent 1";

}  // namespace

absl::Status AgentFile::Save(const std::string& path) const {
  std::string bytes = absl::StrCat(kMagic, "\n");
  for (const auto& [key, value] : fields) absl::StrAppend(&bytes, key, " ", value, "\n");
  absl::StrAppend(&bytes, "end\n");
  for (const std::string& network : networks) {
    absl::StrAppend(&bytes, network.size(), "\n", network);
  }
  return WriteFileAtomically(path, bytes);
}

absl::StatusOr<AgentFile> AgentFile::Load(const std::string& path, const std::string& kind,
                                          const std::map<std::string, std::string>& expected,
                                          size_t num_networks) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open agent file ", path));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t pos = 0;
  auto next_line = [&](std::string* line) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) return false;
    *line = bytes.substr(pos, end - pos);
    pos = end + 1;
    return true;
  };
  std::string line;
  if (!next_line(&line) || line != kMagic) {
    return absl::DataLossError(absl::StrCat(path, " is not a gymrpc agent file"));
  }
  AgentFile file;
  while (true) {
    if (!next_line(&line)) {
      return absl::DataLossError(absl::StrCat("agent file ", path, ": truncated header"));
    }
    if (line == "end") break;
    const size_t space = line.find(' ');
    if (space == std::string::npos) {
      return absl::DataLossError(absl::StrCat("agent file ", path, ": bad line '", line, "'"));
    }
    file.fields[line.substr(0, space)] = line.substr(space + 1);
  }
  if (file.fields["kind"] != kind) {
    return absl::InvalidArgumentError(absl::StrCat(
        "agent file ", path, " holds a '", file.fields["kind"], "' agent, not '", kind, "'"));
  }
  for (const auto& [key, value] : expected) {
    const std::string& found = file.fields[key];
    if (found != value) {
      return absl::InvalidArgumentError(absl::StrCat("agent file ", path, " was saved for ", key,
                                                     " ", found, ", but this agent's is ", value));
    }
  }
  for (size_t i = 0; i < num_networks; ++i) {
    size_t size = 0;
    if (!next_line(&line) || !absl::SimpleAtoi(line, &size) || size > bytes.size() - pos) {
      return absl::DataLossError(absl::StrCat("agent file ", path, ": truncated network ", i));
    }
    file.networks.push_back(bytes.substr(pos, size));
    pos += size;
  }
  if (pos != bytes.size()) {
    return absl::DataLossError(absl::StrCat("agent file ", path, ": trailing bytes"));
  }
  return file;
}

}  // namespace gymrpc::agents
