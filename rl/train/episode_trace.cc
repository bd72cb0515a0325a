#include "rl/train/episode_trace.h"

#include <charconv>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/atomic_file.h"
#include "common/status_macros.h"

namespace gymrpc::train {
namespace {

// The shortest text that reads back as the same double.
std::string Number(double x) {
  char buffer[32];
  const std::to_chars_result written = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, written.ptr);
}

std::vector<std::string> ScalarInfoKeys(const Struct& info) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : info) {
    if (value.is_number() || value.is_bool()) keys.push_back(key);
  }
  return keys;
}

std::string InfoCell(const Struct& info, const std::string& key) {
  auto it = info.find(key);
  if (it == info.end()) return "";
  if (it->second.is_bool()) return it->second.bool_value() ? "1" : "0";
  return it->second.is_number() ? Number(it->second.number_value()) : "";
}

}  // namespace

absl::StatusOr<ResetResult> TraceRecorder::Reset(std::optional<uint64_t> seed,
                                                 const Struct& options) {
  ASSIGN_OR_RETURN(ResetResult result, env_->Reset(seed, options));
  trace_.clear();
  trace_.push_back(TracedStep{.observation = result.observation, .info = result.info});
  return result;
}

absl::StatusOr<StepResult> TraceRecorder::Step(const Tensor& action) {
  ASSIGN_OR_RETURN(StepResult result, env_->Step(action));
  trace_.push_back(TracedStep{.observation = result.observation,
                              .action = action,
                              .reward = result.reward,
                              .terminated = result.terminated,
                              .truncated = result.truncated,
                              .info = result.info});
  return result;
}

absl::Status WriteTraceCsv(const std::vector<TracedStep>& trace, const std::string& path) {
  if (trace.empty()) return absl::InvalidArgumentError("an episode trace starts with its reset");
  const int64_t observation_size = trace.front().observation.size();
  const int64_t action_size = trace.size() > 1 ? trace[1].action->size() : 0;
  const std::vector<std::string> info_keys = ScalarInfoKeys(trace.front().info);
  std::vector<std::string> header = {"step", "time", "reward", "return", "terminated", "truncated"};
  for (int64_t i = 0; i < observation_size; ++i) header.push_back(absl::StrCat("observation_", i));
  for (int64_t i = 0; i < action_size; ++i) header.push_back(absl::StrCat("action_", i));
  for (const std::string& key : info_keys) header.push_back(absl::StrCat("info_", key));

  std::string csv = absl::StrCat(absl::StrJoin(header, ","), "\n");
  double accumulated = 0.0;
  for (size_t step = 0; step < trace.size(); ++step) {
    const TracedStep& traced = trace[step];
    accumulated += traced.reward;
    const auto time = traced.info.find("time");
    std::vector<std::string> row = {absl::StrCat(step),
                                    time != traced.info.end() && time->second.is_number()
                                        ? Number(time->second.number_value())
                                        : absl::StrCat(step),
                                    Number(traced.reward),
                                    Number(accumulated),
                                    traced.terminated ? "1" : "0",
                                    traced.truncated ? "1" : "0"};
    for (int64_t i = 0; i < observation_size; ++i) {
      row.push_back(Number(traced.observation.AsDouble(i)));
    }
    for (int64_t i = 0; i < action_size; ++i) {
      row.push_back(traced.action ? Number(traced.action->AsDouble(i)) : "");
    }
    for (const std::string& key : info_keys) row.push_back(InfoCell(traced.info, key));
    absl::StrAppend(&csv, absl::StrJoin(row, ","), "\n");
  }
  return WriteFileAtomically(path, csv);
}

}  // namespace gymrpc::train
