// Exploration over a row of action values (one state's Q values): greedy with random
// tie-breaking, epsilon-greedy, and softmax (Boltzmann) with a temperature; and Exploration,
// which picks one of them and decays its epsilon or temperature by a Schedule.
//
//   epsilon-greedy   with probability epsilon a uniformly random action, otherwise the greedy
//                    one; start high and lower it to move from exploring to exploiting.
//   softmax          action a with probability exp(Q(a) / T) / sum_b exp(Q(b) / T): a large
//                    temperature T explores (nearly uniform), a small one exploits (nearly
//                    greedy). Computed as exp((Q(a) - max Q) / T), so large values or a small T
//                    never overflow.
//
// Draws: every function takes the caller's Rng and draws a fixed, documented amount from it,
// so a seeded agent acts the same on every run.
#ifndef GYMRPC_RL_AGENTS_EXPLORATION_H_
#define GYMRPC_RL_AGENTS_EXPLORATION_H_

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "common/rng.h"
#include "rl/agents/hyperparameters.h"
#include "rl/agents/schedule.h"

namespace gymrpc::agents {

// The index of the largest value, ties broken uniformly at random: one rng.Integers(0, k)
// draw when k > 1 values tie for the maximum, no draw otherwise. `values` must not be empty.
int64_t GreedyAction(std::span<const double> values, Rng& rng);

// The lowest index of the largest value (no randomness).
int64_t FirstGreedyAction(std::span<const double> values);

// One rng.Uniform() draw u; when u < epsilon, a uniform action (rng.Integers(0, n)), otherwise
// GreedyAction. epsilon 0 is greedy, 1 uniformly random.
int64_t EpsilonGreedyAction(std::span<const double> values, double epsilon, Rng& rng);

// The softmax probabilities of `values` at `temperature`; temperature <= 0 is the limit
// T -> 0: uniform over the values that tie for the maximum.
std::vector<double> SoftmaxProbabilities(std::span<const double> values, double temperature);

// An action drawn from SoftmaxProbabilities with one rng.Uniform() draw (inverse CDF).
int64_t SoftmaxAction(std::span<const double> values, double temperature, Rng& rng);

enum class ExplorationKind { kEpsilonGreedy, kSoftmax };

struct ExplorationConfig {
  ExplorationKind kind = ExplorationKind::kEpsilonGreedy;
  // Used when kind is kEpsilonGreedy; values in [0, 1].
  ScheduleConfig epsilon = {.name = "epsilon",
                            .kind = ScheduleKind::kExponential,
                            .initial = 1.0,
                            .floor = 0.05,
                            .decay = 0.01,
                            .decay_duration = 1000};
  // Used when kind is kSoftmax; values >= 0 (0 is greedy).
  ScheduleConfig temperature = {.name = "temperature",
                                .kind = ScheduleKind::kExponential,
                                .initial = 1.0,
                                .floor = 0.05,
                                .decay = 0.01,
                                .decay_duration = 1000};
};

// Reads --exploration (epsilon_greedy or softmax), then the schedule of the chosen one only
// (--epsilon* or --temperature*, see schedule.h), with the defaults of ExplorationConfig. The
// other one's flags are not read, so giving them is an unknown-hyperparameter error rather
// than a silently ignored flag.
ExplorationConfig ReadExplorationConfig(Hyperparameters& hyperparameters,
                                        const std::string& unit = "episodes");

class Exploration {
 public:
  // InvalidArgument for an invalid schedule, an epsilon outside [0, 1] or a negative
  // temperature.
  static absl::StatusOr<Exploration> Make(const ExplorationConfig& config);

  // The exploring action at time t: EpsilonGreedyAction or SoftmaxAction with Value(t).
  int64_t Select(std::span<const double> values, int64_t t, Rng& rng) const;
  // Epsilon or temperature at time t.
  double Value(int64_t t) const { return schedule_.Value(t); }
  // "epsilon" or "temperature", the metric name of Value.
  const std::string& parameter_name() const { return schedule_.config().name; }
  ExplorationKind kind() const { return kind_; }

 private:
  Exploration(ExplorationKind kind, Schedule schedule)
      : kind_(kind), schedule_(std::move(schedule)) {}

  ExplorationKind kind_;
  Schedule schedule_;
};

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_EXPLORATION_H_
