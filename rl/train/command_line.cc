#include "rl/train/command_line.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace gymrpc::train {

absl::StatusOr<CommandLine> CommandLine::Parse(int argc, char** argv, const FlagNames& names) {
  CommandLine flags;
  for (int i = 1; i < argc; ++i) {
    absl::string_view arg = argv[i];
    const bool dashed = absl::ConsumePrefix(&arg, "--");
    const size_t equals = arg.find('=');
    if (!dashed ||
        (equals == absl::string_view::npos && !names.switches.contains(std::string(arg)))) {
      return absl::InvalidArgumentError(absl::StrCat("'", argv[i], "' is not --name=value"));
    }
    const std::string name(arg.substr(0, equals));
    const std::string value =
        equals == absl::string_view::npos ? "true" : std::string(arg.substr(equals + 1));
    if (!names.tool.contains(name)) {
      flags.hyperparameters_[name] = value;
    } else if (names.repeated.contains(name)) {
      flags.tool_[name].push_back(value);
    } else {
      flags.tool_[name] = {value};
    }
  }
  return flags;
}

std::string CommandLine::Get(const std::string& name, const std::string& fallback) const {
  auto it = tool_.find(name);
  return it == tool_.end() ? fallback : it->second.back();
}

std::vector<std::string> CommandLine::GetAll(const std::string& name) const {
  auto it = tool_.find(name);
  return it == tool_.end() ? std::vector<std::string>{} : it->second;
}

absl::StatusOr<int64_t> CommandLine::GetInt(const std::string& name, int64_t fallback) const {
  const std::string text = Get(name);
  if (text.empty()) return fallback;
  int64_t value = 0;
  if (!absl::SimpleAtoi(text, &value) || value < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, "=", text, ": expected a whole number >= 0"));
  }
  return value;
}

absl::StatusOr<bool> CommandLine::GetSwitch(const std::string& name) const {
  const std::string text = Get(name, "false");
  if (text != "true" && text != "false") {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, "=", text, ": expected true or false"));
  }
  return text == "true";
}

}  // namespace gymrpc::train
