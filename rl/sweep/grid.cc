#include "rl/sweep/grid.h"

#include <cmath>
#include <set>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "common/status_macros.h"

namespace gymrpc::sweep {
namespace {

std::string FormatValue(double value) { return absl::StrFormat("%.6g", value); }

// The values of a "log:A:B:N" or "lin:A:B:N" item.
absl::StatusOr<std::vector<std::string>> ExpandRange(const std::string& item) {
  const std::vector<std::string> parts = absl::StrSplit(item, ':');
  double from = 0.0;
  double to = 0.0;
  int64_t count = 0;
  if (parts.size() != 4 || !absl::SimpleAtod(parts[1], &from) || !std::isfinite(from) ||
      !absl::SimpleAtod(parts[2], &to) || !std::isfinite(to) ||
      !absl::SimpleAtoi(parts[3], &count) || count < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", item, "': expected ", parts[0], ":A:B:N with numbers A, B and N >= 1"));
  }
  const bool log = parts[0] == "log";
  if (log && !(from * to > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", item, "': a log range needs A and B nonzero and of one sign"));
  }
  std::vector<std::string> values;
  for (int64_t i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    values.push_back(FormatValue(log ? from * std::pow(to / from, t) : from + (to - from) * t));
  }
  return values;
}

bool IsRange(const std::string& item) {
  return absl::StartsWith(item, "log:") || absl::StartsWith(item, "lin:");
}

}  // namespace

absl::StatusOr<GridAxis> ParseGridFlag(const std::string& text) {
  const auto invalid = [&text](const std::string& why) {
    return absl::InvalidArgumentError(absl::StrCat("--grid=", text, ": ", why));
  };
  const size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) return invalid("expected NAME=VALUES");
  GridAxis axis{.name = text.substr(0, equals), .values = {}};
  const std::string list = text.substr(equals + 1);
  const char separator = absl::StrContains(list, ';') ? ';' : ',';
  std::set<std::string> seen;
  for (const std::string& item : std::vector<std::string>(absl::StrSplit(list, separator))) {
    if (item.empty()) return invalid("an empty value");
    std::vector<std::string> values = {item};
    if (IsRange(item)) {
      absl::StatusOr<std::vector<std::string>> expanded = ExpandRange(item);
      if (!expanded.ok()) return invalid(std::string(expanded.status().message()));
      values = *std::move(expanded);
    }
    for (std::string& value : values) {
      if (!seen.insert(value).second) return invalid(absl::StrCat("the value ", value, " twice"));
      axis.values.push_back(std::move(value));
    }
  }
  return axis;
}

absl::StatusOr<Grid> Grid::Make(std::vector<GridAxis> axes) {
  std::set<std::string> names;
  for (const GridAxis& axis : axes) {
    if (!names.insert(axis.name).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("--grid: ", axis.name, " is given twice; put all its values in one flag"));
    }
  }
  return Grid(std::move(axes));
}

int64_t Grid::size() const {
  int64_t size = 1;
  for (const GridAxis& axis : axes_) size *= static_cast<int64_t>(axis.values.size());
  return size;
}

std::vector<std::string> Grid::Combination(int64_t index) const {
  std::vector<std::string> values(axes_.size());
  // The last axis varies fastest.
  for (size_t i = axes_.size(); i-- > 0;) {
    const auto count = static_cast<int64_t>(axes_[i].values.size());
    values[i] = axes_[i].values[static_cast<size_t>(index % count)];
    index /= count;
  }
  return values;
}

}  // namespace gymrpc::sweep
