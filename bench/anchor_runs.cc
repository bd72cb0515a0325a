#include "bench/anchor_runs.h"

#include <stdio.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace gymrpc::bench {
namespace {

constexpr char kRltoolsScript[] = "rltools_td3_pendulum";
constexpr char kSb3Script[] = "sb3_dqn_cartpole.py";

// `text` as one word of a shell command.
std::string Quoted(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

// The last line a shell command printed that starts with '{', once it exited 0.
absl::StatusOr<std::string> JsonLineOf(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return absl::InternalError(absl::StrCat("cannot run ", command));
  std::string output;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof(buffer), pipe)) > 0;) output.append(buffer, n);
  const int status = pclose(pipe);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return absl::InternalError(absl::StrCat(command, " failed (status ", status, "): ", output));
  }
  std::string line;
  size_t start = 0;
  while (start < output.size()) {
    size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    if (output[start] == '{') line = output.substr(start, end - start);
    start = end + 1;
  }
  if (line.empty()) {
    return absl::InternalError(absl::StrCat(command, " printed no JSON line: ", output));
  }
  return line;
}

}  // namespace

std::optional<double> JsonNumber(const std::string& line, const std::string& key) {
  const std::string quoted_key = absl::StrCat("\"", key, "\":");
  const size_t at = line.find(quoted_key);
  if (at == std::string::npos) return std::nullopt;
  const char* begin = line.c_str() + at + quoted_key.size();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin) return std::nullopt;  // null, or not a number
  return value;
}

Anchors::Anchors(std::string folder, std::string python)
    : folder_(std::move(folder)), python_(std::move(python)) {
  if (folder_.empty()) {
    missing_ = "no anchors folder given (--anchors)";
    return;
  }
  for (const char* script : {kRltoolsScript, kSb3Script}) {
    if (!std::filesystem::exists(std::filesystem::path(folder_) / script)) {
      missing_ = absl::StrCat(folder_, " has no ", script);
      return;
    }
  }
}

absl::StatusOr<AnchorRun> Anchors::RltoolsTd3Pendulum(int seed) const {
  const std::string command =
      absl::StrCat(Quoted((std::filesystem::path(folder_) / kRltoolsScript).string()), " ", seed);
  absl::StatusOr<std::string> line = JsonLineOf(command);
  if (!line.ok()) return line.status();
  const std::optional<double> seconds = JsonNumber(*line, "wall_seconds");
  const std::optional<double> mean_return = JsonNumber(*line, "mean_return");
  if (!seconds) return absl::InternalError(absl::StrCat("no wall_seconds in ", *line));
  return AnchorRun{.reached = mean_return.has_value() && *mean_return >= -200,
                   .seconds = *seconds,
                   .result = mean_return.value_or(0)};
}

absl::StatusOr<AnchorRun> Anchors::Sb3DqnCartPole(int seed, int64_t max_steps) const {
  const std::string command = absl::StrCat(
      "PYTHONPATH=", Quoted((std::filesystem::path(folder_) / "python").string()), " ",
      Quoted(python_), " ", Quoted((std::filesystem::path(folder_) / kSb3Script).string()),
      " --seed=", seed, " --steps=", max_steps);
  absl::StatusOr<std::string> line = JsonLineOf(command);
  if (!line.ok()) return line.status();
  const std::optional<double> to_475 = JsonNumber(*line, "seconds_to_475");
  const std::optional<double> steps_to_475 = JsonNumber(*line, "steps_to_475");
  const std::optional<double> training = JsonNumber(*line, "training_seconds");
  if (!training) return absl::InternalError(absl::StrCat("no training_seconds in ", *line));
  return AnchorRun{.reached = to_475.has_value(),
                   .seconds = to_475.value_or(*training),
                   .result = steps_to_475.value_or(static_cast<double>(max_steps))};
}

}  // namespace gymrpc::bench
