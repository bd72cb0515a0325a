#include "rl/train/kwargs_flag.h"

#include <optional>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace gymrpc::train {
namespace {

// Splits at the commas that are not inside brackets; nullopt when brackets do not balance.
std::optional<std::vector<std::string>> SplitTopLevel(absl::string_view text) {
  std::vector<std::string> parts;
  std::string current;
  int depth = 0;
  for (char c : text) {
    if (c == '[') ++depth;
    if (c == ']' && --depth < 0) return std::nullopt;
    if (c == ',' && depth == 0) {
      parts.push_back(current);
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (depth != 0) return std::nullopt;
  parts.push_back(current);
  return parts;
}

absl::StatusOr<Value> ParseValue(absl::string_view text) {
  text = absl::StripAsciiWhitespace(text);
  if (text == "true") return Value(true);
  if (text == "false") return Value(false);
  if (double number = 0; absl::SimpleAtod(text, &number)) return Value(number);
  if (absl::ConsumePrefix(&text, "[")) {
    if (!absl::ConsumeSuffix(&text, "]")) {
      return absl::InvalidArgumentError(absl::StrCat("unbalanced brackets in '[", text, "'"));
    }
    List list;
    if (absl::StripAsciiWhitespace(text).empty()) return Value(list);
    std::optional<std::vector<std::string>> items = SplitTopLevel(text);
    if (!items)
      return absl::InvalidArgumentError(absl::StrCat("unbalanced brackets in '[", text, "]'"));
    for (const std::string& item : *items) {
      absl::StatusOr<Value> value = ParseValue(item);
      if (!value.ok()) return value.status();
      list.push_back(*std::move(value));
    }
    return Value(std::move(list));
  }
  return Value(std::string(text));
}

}  // namespace

absl::StatusOr<Struct> ParseKwargsFlag(const std::string& text) {
  Struct kwargs;
  if (absl::StripAsciiWhitespace(text).empty()) return kwargs;
  std::optional<std::vector<std::string>> parts = SplitTopLevel(text);
  if (!parts) {
    return absl::InvalidArgumentError(absl::StrCat("--env_kwargs=", text, ": unbalanced brackets"));
  }
  for (const std::string& part : *parts) {
    const size_t equals = part.find('=');
    const std::string key(absl::StripAsciiWhitespace(part.substr(0, equals)));
    if (equals == std::string::npos || key.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--env_kwargs: '", part, "' is not of the form key=value"));
    }
    if (kwargs.contains(key)) {
      return absl::InvalidArgumentError(absl::StrCat("--env_kwargs: '", key, "' is given twice"));
    }
    absl::StatusOr<Value> value = ParseValue(part.substr(equals + 1));
    if (!value.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("--env_kwargs: ", key, ": ", value.status().message()));
    }
    kwargs.emplace(key, *std::move(value));
  }
  return kwargs;
}

}  // namespace gymrpc::train
