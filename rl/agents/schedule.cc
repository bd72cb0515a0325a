#include "rl/agents/schedule.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"

namespace gymrpc::agents {

const char* ScheduleKindName(ScheduleKind kind) {
  switch (kind) {
    case ScheduleKind::kConstant:
      return "constant";
    case ScheduleKind::kLinear:
      return "linear";
    case ScheduleKind::kExponential:
      return "exponential";
    case ScheduleKind::kPolynomial:
      return "polynomial";
  }
  return "unknown";
}

absl::StatusOr<Schedule> Schedule::Make(const ScheduleConfig& config) {
  const std::string& name = config.name;
  if (!std::isfinite(config.initial)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, "=", config.initial, ": expected a finite number"));
  }
  if (!std::isfinite(config.floor)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, "_min=", config.floor, ": expected a finite number"));
  }
  if (!std::isfinite(config.decay) || config.decay < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, "_decay=", config.decay, ": expected a finite number >= 0"));
  }
  if (config.decay_duration < 1) {
    return absl::InvalidArgumentError(absl::StrCat("--", name, "_decay_", config.unit, "=",
                                                   config.decay_duration,
                                                   ": expected a whole number >= 1"));
  }
  if (config.kind != ScheduleKind::kConstant && config.floor > config.initial) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--", name, "_min=", config.floor, " is above --", name, "=", config.initial, ": a ",
        ScheduleKindName(config.kind), " schedule decays from --", name, " down to --", name,
        "_min; lower --", name, "_min or use --", name, "_schedule=constant"));
  }
  return Schedule(config);
}

Schedule Schedule::Constant(double value) {
  return Schedule(ScheduleConfig{.kind = ScheduleKind::kConstant, .initial = value});
}

double Schedule::Value(int64_t t) const {
  const double time = static_cast<double>(std::max<int64_t>(t, 0));
  switch (config_.kind) {
    case ScheduleKind::kConstant:
      return config_.initial;
    case ScheduleKind::kLinear: {
      if (t >= config_.decay_duration) return config_.floor;
      const double fraction = time / static_cast<double>(config_.decay_duration);
      return config_.initial + (config_.floor - config_.initial) * fraction;
    }
    case ScheduleKind::kExponential:
      return std::max(config_.floor, config_.initial * std::exp(-config_.decay * time));
    case ScheduleKind::kPolynomial:
      return std::max(config_.floor, config_.initial * std::pow(1.0 + time, -config_.decay));
  }
  return config_.initial;
}

ScheduleConfig ReadScheduleConfig(Hyperparameters& hyperparameters, const std::string& name,
                                  const ScheduleDefaults& defaults, const std::string& unit) {
  ScheduleConfig config;
  config.name = name;
  config.unit = unit;
  config.initial =
      hyperparameters.Double(name, defaults.initial, defaults.min_value, defaults.max_value);
  config.floor = hyperparameters.Double(absl::StrCat(name, "_min"), defaults.floor,
                                        defaults.min_value, defaults.max_value);
  const std::string kind =
      hyperparameters.Choice(absl::StrCat(name, "_schedule"), ScheduleKindName(defaults.kind),
                             {"constant", "linear", "exponential", "polynomial"});
  config.kind = kind == "linear"        ? ScheduleKind::kLinear
                : kind == "exponential" ? ScheduleKind::kExponential
                : kind == "polynomial"  ? ScheduleKind::kPolynomial
                                        : ScheduleKind::kConstant;
  config.decay = hyperparameters.Double(absl::StrCat(name, "_decay"), defaults.decay, 0.0);
  config.decay_duration =
      hyperparameters.Int(absl::StrCat(name, "_decay_", unit), defaults.decay_duration, /*min=*/1);
  return config;
}

}  // namespace gymrpc::agents
