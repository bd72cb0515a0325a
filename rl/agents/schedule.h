// Schedule: a value that decays with time, for epsilon, the softmax temperature and the
// learning rate. Time t counts whatever the agent counts (episodes for the tabular agents,
// steps for others); the schedule only maps t to a value:
//
//   constant      value(t) = initial
//   linear        value(t) = initial + (floor - initial) * min(t, decay_duration) / decay_duration
//                 (reaches the floor at t = decay_duration and stays there)
//   exponential   value(t) = max(floor, initial * exp(-decay * t))
//                 (decay is a rate per unit of t: 0 keeps the initial value, 0.01 a unit takes
//                 e-fold 100 units; *Reinforcement Learning for Control of Mechatronic Systems*,
//                 section 3.1.3, swept 1e-3 ... 1e-1)
//   polynomial    value(t) = max(floor, initial / (1 + t)^decay)
//                 (decay is the power: 0 keeps the initial value, 1 is the harmonic
//                 initial / (1 + t); as a step size counted per state-action visit, a power in
//                 (0.5, 1] meets the Robbins-Monro conditions for Q-learning to converge)
//
// Every agent reads a schedule named NAME from the same flags (ReadScheduleConfig), so
// --epsilon_decay means the same for every agent:
//   --NAME                  the initial value
//   --NAME_min              the floor
//   --NAME_schedule         constant, linear, exponential or polynomial
//   --NAME_decay            the exponential rate per unit of t, or the polynomial power
//   --NAME_decay_UNIT       linear: units of t to reach the floor (UNIT is what t counts:
//                           "episodes", "steps", or "visits" for a tabular learning rate)
#ifndef GYMRPC_RL_AGENTS_SCHEDULE_H_
#define GYMRPC_RL_AGENTS_SCHEDULE_H_

#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "rl/agents/hyperparameters.h"

namespace gymrpc::agents {

enum class ScheduleKind { kConstant, kLinear, kExponential, kPolynomial };

// "constant", "linear", "exponential", "polynomial".
const char* ScheduleKindName(ScheduleKind kind);

struct ScheduleConfig {
  // The flag prefix ("epsilon"), used in error messages.
  std::string name = "value";
  ScheduleKind kind = ScheduleKind::kConstant;
  double initial = 1.0;
  // The floor; must not exceed `initial` unless the schedule is constant.
  double floor = 0.0;
  // Exponential: the rate per unit of t; polynomial: the power. >= 0.
  double decay = 0.0;
  // Linear: the units of t to reach the floor, >= 1.
  int64_t decay_duration = 1;
  // What t counts ("episodes", "steps", "visits"), used in flag names and messages.
  std::string unit = "episodes";
};

class Schedule {
 public:
  // InvalidArgument, naming the flag, for a non-finite value, a floor above the initial value,
  // a negative decay or a duration below 1.
  static absl::StatusOr<Schedule> Make(const ScheduleConfig& config);
  // Always `value`.
  static Schedule Constant(double value);

  // The value at time t (t < 0 counts as 0).
  double Value(int64_t t) const;

  const ScheduleConfig& config() const { return config_; }

 private:
  explicit Schedule(ScheduleConfig config) : config_(std::move(config)) {}

  ScheduleConfig config_;
};

// Defaults and allowed range of a schedule's flags.
struct ScheduleDefaults {
  double initial = 1.0;
  double floor = 0.0;
  ScheduleKind kind = ScheduleKind::kConstant;
  double decay = 0.0;
  int64_t decay_duration = 1000;
  // Bounds (inclusive) of the initial value and the floor.
  double min_value = 0.0;
  double max_value = std::numeric_limits<double>::infinity();
};

// Reads --NAME, --NAME_min, --NAME_schedule, --NAME_decay and --NAME_decay_UNIT (see the top
// of this file). Parse errors go to `hyperparameters` (reported by its Finish()); consistency
// between the fields is checked by Schedule::Make.
ScheduleConfig ReadScheduleConfig(Hyperparameters& hyperparameters, const std::string& name,
                                  const ScheduleDefaults& defaults,
                                  const std::string& unit = "episodes");

}  // namespace gymrpc::agents

#endif  // GYMRPC_RL_AGENTS_SCHEDULE_H_
