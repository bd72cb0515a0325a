#include "rl/agents/exploration.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace gymrpc::agents {

int64_t GreedyAction(std::span<const double> values, Rng& rng) {
  assert(!values.empty());
  const double best = *std::max_element(values.begin(), values.end());
  const auto ties = static_cast<int64_t>(std::count(values.begin(), values.end(), best));
  int64_t pick = ties > 1 ? rng.Integers(0, ties) : 0;
  for (size_t a = 0; a < values.size(); ++a) {
    if (values[a] == best && pick-- == 0) return static_cast<int64_t>(a);
  }
  return 0;
}

int64_t FirstGreedyAction(std::span<const double> values) {
  assert(!values.empty());
  return std::max_element(values.begin(), values.end()) - values.begin();
}

int64_t EpsilonGreedyAction(std::span<const double> values, double epsilon, Rng& rng) {
  if (rng.Uniform() < epsilon) return rng.Integers(0, static_cast<int64_t>(values.size()));
  return GreedyAction(values, rng);
}

std::vector<double> SoftmaxProbabilities(std::span<const double> values, double temperature) {
  std::vector<double> weights(values.size(), 0.0);
  if (values.empty()) return weights;
  const double best = *std::max_element(values.begin(), values.end());
  double total = 0.0;
  for (size_t a = 0; a < values.size(); ++a) {
    if (temperature > 0.0) {
      weights[a] = std::exp((values[a] - best) / temperature);
    } else {
      weights[a] = values[a] == best ? 1.0 : 0.0;
    }
    total += weights[a];  // >= 1: the best value's weight is exp(0).
  }
  for (double& weight : weights) weight /= total;
  return weights;
}

int64_t SoftmaxAction(std::span<const double> values, double temperature, Rng& rng) {
  const std::vector<double> probabilities = SoftmaxProbabilities(values, temperature);
  const double u = rng.Uniform();
  double cumulative = 0.0;
  int64_t last_possible = 0;
  for (size_t a = 0; a < probabilities.size(); ++a) {
    if (probabilities[a] == 0.0) continue;
    last_possible = static_cast<int64_t>(a);
    cumulative += probabilities[a];
    if (u < cumulative) return last_possible;
  }
  // Rounding left the cumulative sum just below u.
  return last_possible;
}

ExplorationConfig ReadExplorationConfig(Hyperparameters& hyperparameters, const std::string& unit) {
  ExplorationConfig config;
  const std::string kind =
      hyperparameters.Choice("exploration", "epsilon_greedy", {"epsilon_greedy", "softmax"});
  config.kind = kind == "softmax" ? ExplorationKind::kSoftmax : ExplorationKind::kEpsilonGreedy;
  auto defaults_of = [](const ScheduleConfig& schedule, double max_value) {
    return ScheduleDefaults{.initial = schedule.initial,
                            .floor = schedule.floor,
                            .kind = schedule.kind,
                            .decay = schedule.decay,
                            .decay_duration = schedule.decay_duration,
                            .min_value = 0.0,
                            .max_value = max_value};
  };
  if (config.kind == ExplorationKind::kEpsilonGreedy) {
    config.epsilon = ReadScheduleConfig(hyperparameters, "epsilon",
                                        defaults_of(config.epsilon, /*max_value=*/1.0), unit);
  } else {
    config.temperature = ReadScheduleConfig(
        hyperparameters, "temperature",
        defaults_of(config.temperature, std::numeric_limits<double>::infinity()), unit);
  }
  return config;
}

absl::StatusOr<Exploration> Exploration::Make(const ExplorationConfig& config) {
  const bool epsilon_greedy = config.kind == ExplorationKind::kEpsilonGreedy;
  const ScheduleConfig& schedule_config = epsilon_greedy ? config.epsilon : config.temperature;
  ASSIGN_OR_RETURN(Schedule schedule, Schedule::Make(schedule_config));
  const double max_value = epsilon_greedy ? 1.0 : std::numeric_limits<double>::infinity();
  for (const auto& [suffix, value] : {std::pair<const char*, double>{"", schedule_config.initial},
                                      {"_min", schedule_config.floor}}) {
    if (value < 0.0 || value > max_value) {
      return absl::InvalidArgumentError(
          absl::StrCat("--", schedule_config.name, suffix, "=", value, ": expected ",
                       epsilon_greedy ? "a probability in [0, 1]" : "a temperature >= 0"));
    }
  }
  return Exploration(config.kind, std::move(schedule));
}

int64_t Exploration::Select(std::span<const double> values, int64_t t, Rng& rng) const {
  const double value = Value(t);
  return kind_ == ExplorationKind::kEpsilonGreedy ? EpsilonGreedyAction(values, value, rng)
                                                  : SoftmaxAction(values, value, rng);
}

}  // namespace gymrpc::agents
