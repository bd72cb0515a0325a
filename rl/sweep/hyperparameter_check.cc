#include "rl/sweep/hyperparameter_check.h"

#include <map>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "rl/train/training_setup.h"

namespace gymrpc::sweep {

absl::StatusOr<int64_t> CheckHyperparameters(const train::TrainingSettings& sweep, const Grid& grid,
                                             const std::set<std::string>& fixed,
                                             const Space& observation_space,
                                             const Space& action_space) {
  std::set<std::string> read;
  std::optional<int64_t> first_valid;
  absl::Status first_error;
  for (int64_t c = 0; c < grid.size(); ++c) {
    train::TrainingSettings settings = sweep;
    const std::vector<std::string> values = grid.Combination(c);
    for (size_t i = 0; i < values.size(); ++i) {
      settings.hyperparameters[grid.axes()[i].name] = values[i];
    }
    std::map<std::string, std::string> used;
    absl::StatusOr<std::unique_ptr<agents::Agent>> agent =
        train::MakeTrainingAgent(settings, observation_space, action_space, &used);
    if (agent.status().code() == absl::StatusCode::kNotFound) return agent.status();
    for (const auto& [name, value] : used) read.insert(name);
    if (agent.ok() && !first_valid) first_valid = c;
    if (!agent.ok() && first_error.ok()) first_error = agent.status();
  }
  const std::string takes =
      absl::StrCat("; ", sweep.agent, " on ", sweep.env_id, " takes: ", absl::StrJoin(read, ", "));
  for (const GridAxis& axis : grid.axes()) {
    if (!read.contains(axis.name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--grid=", axis.name, "=...: unknown hyperparameter", takes));
    }
  }
  for (const std::string& name : fixed) {
    if (!read.contains(name)) {
      return absl::InvalidArgumentError(absl::StrCat("unknown hyperparameter --", name, takes));
    }
  }
  if (!first_valid) {
    return absl::InvalidArgumentError(absl::StrCat(
        "no combination of the grid makes an agent; the first: ", first_error.message()));
  }
  return *first_valid;
}

}  // namespace gymrpc::sweep
