// CommandLine: the --name=value arguments of gymrpc-train and gymrpc-sweep, split into the
// tool's own flags and the rest, which are the agent's hyperparameters (named after its config
// fields, agents/hyperparameters.h). A tool flag given twice keeps its last value, except the
// repeated ones (gymrpc-sweep's --grid), which keep every value in order.
#ifndef GYMRPC_RL_TRAIN_COMMAND_LINE_H_
#define GYMRPC_RL_TRAIN_COMMAND_LINE_H_

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace gymrpc::train {

struct FlagNames {
  // The tool's own flags; every other name is a hyperparameter.
  std::set<std::string> tool;
  // Tool flags that may be given bare: --resume means --resume=true.
  std::set<std::string> switches;
  // Tool flags that may be given several times.
  std::set<std::string> repeated;
};

class CommandLine {
 public:
  // InvalidArgument, naming it, for an argument that is not --name=value (or a bare switch).
  static absl::StatusOr<CommandLine> Parse(int argc, char** argv, const FlagNames& names);

  bool Has(const std::string& name) const { return tool_.contains(name); }
  // The last value of a tool flag, or `fallback`.
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  // Every value of a repeated tool flag, in the order given.
  std::vector<std::string> GetAll(const std::string& name) const;
  // A whole number >= 0, or `fallback` when the flag is absent.
  absl::StatusOr<int64_t> GetInt(const std::string& name, int64_t fallback) const;
  // A switch: false when absent, true when given bare or =true.
  absl::StatusOr<bool> GetSwitch(const std::string& name) const;

  // The hyperparameter flags, by name.
  const std::map<std::string, std::string>& hyperparameters() const { return hyperparameters_; }

 private:
  std::map<std::string, std::vector<std::string>> tool_;
  std::map<std::string, std::string> hyperparameters_;
};

}  // namespace gymrpc::train

#endif  // GYMRPC_RL_TRAIN_COMMAND_LINE_H_
