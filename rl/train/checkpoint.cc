#include "rl/train/checkpoint.h"

#include <filesystem>
#include <map>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "common/atomic_file.h"
#include "common/status_macros.h"
#include "common/text_file.h"

namespace gymrpc::train {
namespace {

constexpr char kMagic[] = "gymrpc-checkpoint 1";
constexpr char kFileName[] = "checkpoint";
constexpr char kPolicyPrefix[] = "checkpoint_policy_";

// %.17g: a double read back is the double written (the best return is compared with later
// evaluations).
std::string Exact(double value) { return absl::StrFormat("%.17g", value); }

std::string Render(const Checkpoint& checkpoint) {
  return absl::StrCat(kMagic, "\n", "steps ", checkpoint.steps, "\n", "episodes ",
                      checkpoint.episodes, "\n", "evaluations ", checkpoint.evaluations, "\n",
                      "best_eval_mean_return ", Exact(checkpoint.best_eval_mean_return), "\n",
                      "best_eval_step ", checkpoint.best_eval_step, "\n", "stopped_early ",
                      checkpoint.stopped_early ? 1 : 0, "\n", "wall_seconds ",
                      Exact(checkpoint.wall_seconds), "\n", "number ", checkpoint.number, "\n",
                      "policy ", checkpoint.policy_file, "\n");
}

// The value of `key`, DataLoss naming the file when it is missing.
absl::StatusOr<std::string> Field(const std::map<std::string, std::string>& fields,
                                  const std::string& key, const std::string& path) {
  auto it = fields.find(key);
  if (it == fields.end()) {
    return absl::DataLossError(absl::StrCat("checkpoint ", path, " has no '", key, "' line"));
  }
  return it->second;
}

absl::StatusOr<int64_t> IntField(const std::map<std::string, std::string>& fields,
                                 const std::string& key, const std::string& path) {
  ASSIGN_OR_RETURN(std::string text, Field(fields, key, path));
  int64_t value = 0;
  if (!absl::SimpleAtoi(text, &value)) {
    return absl::DataLossError(
        absl::StrCat("checkpoint ", path, ": '", key, " ", text, "' is not a whole number"));
  }
  return value;
}

absl::StatusOr<double> DoubleField(const std::map<std::string, std::string>& fields,
                                   const std::string& key, const std::string& path) {
  ASSIGN_OR_RETURN(std::string text, Field(fields, key, path));
  double value = 0;
  if (!absl::SimpleAtod(text, &value)) {
    return absl::DataLossError(
        absl::StrCat("checkpoint ", path, ": '", key, " ", text, "' is not a number"));
  }
  return value;
}

}  // namespace

absl::Status SaveCheckpoint(const std::string& dir, const agents::Agent& agent,
                            Checkpoint checkpoint) {
  const std::filesystem::path directory(dir);
  checkpoint.policy_file = absl::StrCat(kPolicyPrefix, checkpoint.number);
  RETURN_IF_ERROR(agent.Save((directory / checkpoint.policy_file).string()));
  RETURN_IF_ERROR(WriteFileAtomically((directory / kFileName).string(), Render(checkpoint)));
  // Earlier agent files, and any that a process killed before its checkpoint file left.
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (absl::StartsWith(name, kPolicyPrefix) && name != checkpoint.policy_file) {
      std::filesystem::remove(entry.path(), error);
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<Checkpoint> ReadCheckpoint(const std::string& dir) {
  const std::filesystem::path directory(dir);
  const std::string path = (directory / kFileName).string();
  if (!std::filesystem::exists(path)) {
    return absl::NotFoundError(absl::StrCat("no checkpoint in ", dir));
  }
  ASSIGN_OR_RETURN(std::string text, ReadWholeFile(path));
  std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
  if (lines.empty() || lines.front() != kMagic) {
    return absl::DataLossError(absl::StrCat(path, " is not a gymrpc checkpoint"));
  }
  std::map<std::string, std::string> fields;
  for (size_t i = 1; i < lines.size(); ++i) {
    const size_t space = lines[i].find(' ');
    if (space == std::string::npos) {
      return absl::DataLossError(absl::StrCat("checkpoint ", path, ": bad line '", lines[i], "'"));
    }
    fields[lines[i].substr(0, space)] = lines[i].substr(space + 1);
  }
  Checkpoint checkpoint;
  ASSIGN_OR_RETURN(checkpoint.steps, IntField(fields, "steps", path));
  ASSIGN_OR_RETURN(checkpoint.episodes, IntField(fields, "episodes", path));
  ASSIGN_OR_RETURN(checkpoint.evaluations, IntField(fields, "evaluations", path));
  ASSIGN_OR_RETURN(checkpoint.best_eval_mean_return,
                   DoubleField(fields, "best_eval_mean_return", path));
  ASSIGN_OR_RETURN(checkpoint.best_eval_step, IntField(fields, "best_eval_step", path));
  ASSIGN_OR_RETURN(const int64_t stopped_early, IntField(fields, "stopped_early", path));
  checkpoint.stopped_early = stopped_early != 0;
  ASSIGN_OR_RETURN(checkpoint.wall_seconds, DoubleField(fields, "wall_seconds", path));
  ASSIGN_OR_RETURN(checkpoint.number, IntField(fields, "number", path));
  ASSIGN_OR_RETURN(checkpoint.policy_file, Field(fields, "policy", path));
  if (checkpoint.steps < 0 || checkpoint.episodes < 0 || checkpoint.evaluations < 0) {
    return absl::DataLossError(absl::StrCat("checkpoint ", path, " has negative counts"));
  }
  if (checkpoint.policy_file.empty() || checkpoint.policy_file.find('/') != std::string::npos ||
      !std::filesystem::exists(directory / checkpoint.policy_file)) {
    return absl::DataLossError(absl::StrCat("checkpoint ", path, " names the agent file '",
                                            checkpoint.policy_file, "', which is not in ", dir));
  }
  return checkpoint;
}

}  // namespace gymrpc::train
