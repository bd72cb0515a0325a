#include "rl/agents/q_learning.h"

#include <cmath>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "rl/agents/rng_streams.h"

namespace gymrpc::agents {
absl::StatusOr<TabularConfig> ReadTabularConfig(Hyperparameters& hyperparameters,
                                                const Space& observation_space,
                                                const Space& action_space) {
  TabularConfig config;
  const ScheduleConfig& lr = config.learning_rate;
  // Read first: it names the linear duration flag (learning_rate_decay_visits).
  const std::string unit =
      hyperparameters.Choice("learning_rate_unit", lr.unit, {"episodes", "visits"});
  config.learning_rate = ReadScheduleConfig(hyperparameters, "learning_rate",
                                            {.initial = lr.initial,
                                             .floor = lr.floor,
                                             .kind = lr.kind,
                                             .decay = lr.decay,
                                             .decay_duration = lr.decay_duration,
                                             .min_value = 0.0,
                                             .max_value = 1.0},
                                            unit);
  config.discount = hyperparameters.Double("discount", config.discount, 0.0, 1.0);
  config.initial_q = hyperparameters.Double("initial_q", config.initial_q);
  config.exploration = ReadExplorationConfig(hyperparameters);
  config.discretizer = ReadDiscretizerConfig(hyperparameters, observation_space, action_space);
  RETURN_IF_ERROR(hyperparameters.Finish());
  return config;
}

absl::StatusOr<TabularAgent::Parts> TabularAgent::MakeParts(const Space& observation_space,
                                                            const Space& action_space,
                                                            const TabularConfig& config) {
  ASSIGN_OR_RETURN(Schedule learning_rate, Schedule::Make(config.learning_rate));
  if (config.learning_rate.unit != "episodes" && config.learning_rate.unit != "visits") {
    return absl::InvalidArgumentError(absl::StrCat(
        "--learning_rate_unit=", config.learning_rate.unit, ": expected episodes or visits"));
  }
  for (const auto& [flag, value] :
       {std::pair<const char*, double>{"learning_rate", config.learning_rate.initial},
        {"learning_rate_min", config.learning_rate.floor},
        {"discount", config.discount}}) {
    if (!(value >= 0.0 && value <= 1.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("--", flag, "=", value, ": expected a number in [0, 1]"));
    }
  }
  if (!std::isfinite(config.initial_q)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--initial_q=", config.initial_q, ": expected a finite number"));
  }
  ASSIGN_OR_RETURN(Exploration exploration, Exploration::Make(config.exploration));
  ASSIGN_OR_RETURN(Discretizer discretizer,
                   Discretizer::Make(observation_space, action_space, config.discretizer));
  if (absl::Status size = QTable::CheckSize(discretizer.num_states(), discretizer.num_actions());
      !size.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(size.message(), "; use fewer observation_bins or action_levels for ",
                     observation_space.ToString(), " -> ", action_space.ToString()));
  }
  return Parts{std::move(discretizer), std::move(learning_rate), std::move(exploration)};
}

TabularAgent::TabularAgent(std::string kind, Space observation_space, Space action_space,
                           Parts parts, const TabularConfig& config, uint64_t seed)
    : kind_(std::move(kind)),
      observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)),
      discretizer_(std::move(parts.discretizer)),
      learning_rate_(std::move(parts.learning_rate)),
      exploration_(std::move(parts.exploration)),
      discount_(config.discount),
      table_(discretizer_.num_states(), discretizer_.num_actions(), config.initial_q),
      explore_rng_(StreamSeed(seed, RngStream::kExplore)),
      greedy_rng_(StreamSeed(seed, RngStream::kGreedyTies)),
      count_visits_(config.learning_rate.unit == "visits"),
      visits_(count_visits_ ? table_.values().size() : 0, 0),
      last_episode_step_size_(learning_rate_.Value(0)) {}

Tensor TabularAgent::Act(const Tensor& observation, bool explore) {
  const int64_t state = discretizer_.State(observation);
  const int64_t action = explore ? ExploreAction(state) : table_.Greedy(state, greedy_rng_);
  return discretizer_.Action(action);
}

int64_t TabularAgent::ExploreAction(int64_t state) {
  return exploration_.Select(table_.Row(state), episodes_, explore_rng_);
}

double TabularAgent::learning_rate() const {
  return count_visits_ ? last_episode_step_size_ : learning_rate_.Value(episodes_);
}

int64_t TabularAgent::visits(int64_t state, int64_t action) const {
  return count_visits_ ? visits_[static_cast<size_t>(state * table_.num_actions() + action)] : 0;
}

void TabularAgent::Update(int64_t state, int64_t action, double target) {
  double step_size = 0.0;
  if (count_visits_) {
    int64_t& n = visits_[static_cast<size_t>(state * table_.num_actions() + action)];
    step_size = learning_rate_.Value(n);
    ++n;
    step_size_sum_ += step_size;
    ++step_size_count_;
  } else {
    step_size = learning_rate_.Value(episodes_);
  }
  double& q = table_(state, action);
  q += step_size * (target - q);
}

void TabularAgent::EndEpisode() {
  if (step_size_count_ > 0) {
    last_episode_step_size_ = step_size_sum_ / static_cast<double>(step_size_count_);
    step_size_sum_ = 0.0;
    step_size_count_ = 0;
  }
  ++episodes_;
}

std::map<std::string, double> TabularAgent::Metrics() const {
  return {{exploration_.parameter_name(), exploration_.Value(episodes_)},
          {"learning_rate", learning_rate()}};
}

absl::Status TabularAgent::Save(const std::string& path) const {
  std::map<std::string, std::string> metadata = discretizer_.Metadata();
  metadata["observation_space"] = observation_space_.ToString();
  metadata["action_space"] = action_space_.ToString();
  metadata["episodes"] = absl::StrCat(episodes_);
  return table_.Save(path, kind_, metadata);
}

absl::Status TabularAgent::Load(const std::string& path) {
  ASSIGN_OR_RETURN(QTableFile file, QTable::Load(path, kind_));
  for (const auto& [key, expected] :
       {std::pair<const char*, std::string>{"observation_space", observation_space_.ToString()},
        {"action_space", action_space_.ToString()}}) {
    const std::string& found = file.metadata[key];
    if (found != expected) {
      return absl::InvalidArgumentError(absl::StrCat("Q-table file ", path, " was saved for ", key,
                                                     " ", found, ", but this agent's is ",
                                                     expected));
    }
  }
  int64_t episodes = 0;
  if (!absl::SimpleAtoi(file.metadata["episodes"], &episodes) || episodes < 0) {
    return absl::InvalidArgumentError(absl::StrCat("Q-table file ", path, ": malformed episodes '",
                                                   file.metadata["episodes"], "'"));
  }
  ASSIGN_OR_RETURN(DiscretizerConfig settings, Discretizer::ConfigFromMetadata(file.metadata));
  absl::StatusOr<Discretizer> discretizer =
      Discretizer::Make(observation_space_, action_space_, settings);
  if (!discretizer.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "Q-table file ", path, ": bad discretizer settings: ", discretizer.status().message()));
  }
  if (file.table.num_states() != discretizer->num_states() ||
      file.table.num_actions() != discretizer->num_actions()) {
    return absl::InvalidArgumentError(
        absl::StrCat("Q-table file ", path, " holds ", file.table.num_states(), " states x ",
                     file.table.num_actions(), " actions, but its discretizer settings give ",
                     discretizer->num_states(), " x ", discretizer->num_actions()));
  }
  discretizer_ = *std::move(discretizer);
  table_ = std::move(file.table);
  episodes_ = episodes;
  if (count_visits_) {  // The file has no visit counts: count from 0 again.
    visits_.assign(table_.values().size(), 0);
    step_size_sum_ = 0.0;
    step_size_count_ = 0;
    last_episode_step_size_ = learning_rate_.Value(0);
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<QLearningAgent>> QLearningAgent::Make(
    const Space& observation_space, const Space& action_space, Hyperparameters& hyperparameters,
    uint64_t seed) {
  ASSIGN_OR_RETURN(TabularConfig config,
                   ReadTabularConfig(hyperparameters, observation_space, action_space));
  return Make(observation_space, action_space, config, seed);
}

absl::StatusOr<std::unique_ptr<QLearningAgent>> QLearningAgent::Make(const Space& observation_space,
                                                                     const Space& action_space,
                                                                     const TabularConfig& config,
                                                                     uint64_t seed) {
  ASSIGN_OR_RETURN(Parts parts, MakeParts(observation_space, action_space, config));
  return std::unique_ptr<QLearningAgent>(new QLearningAgent(
      "q_learning", observation_space, action_space, std::move(parts), config, seed));
}

void QLearningAgent::Observe(const Experience& experience) {
  const Discretizer& d = discretizer();
  const int64_t state = d.State(experience.observation);
  const int64_t action = d.ActionIndex(experience.action);
  double target = experience.reward;
  if (!experience.terminated) {
    target += discount() * table().Max(d.State(experience.next_observation));
  }
  Update(state, action, target);
}

}  // namespace gymrpc::agents
