#include "envs/physics/elevator_config.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"

namespace gymrpc::envs {
namespace {

constexpr size_t kMaxFloors = 100;
// The buffers stop the car this far beyond the extreme floors.
constexpr double kOvertravel = 1.0;
// The counterweight balances the car with this fraction of its rated load aboard.
constexpr double kCounterweightBalance = 0.5;

}  // namespace

std::vector<KwargSpec> ElevatorKwargs(bool discrete) {
  auto number = [](const char* name, double value, double min, double max,
                   const char* description) {
    return KwargSpec{.name = name,
                     .type = KwargType::kDouble,
                     .default_value = Value(value),
                     .description = description,
                     .min = min,
                     .max = max};
  };
  const ElevatorConfig defaults;
  List floors;
  for (double floor : defaults.floors) floors.emplace_back(floor);
  std::vector<KwargSpec> kwargs = {
      {.name = "mode",
       .type = KwargType::kString,
       .default_value = Value("agent"),
       .description = "agent: the action is the torque; pid: the reference PID drives and the "
                      "action is ignored; residual: PID torque + action, clipped to +-50",
       .choices = {"agent", "pid", "residual"}},
      {.name = "floors",
       .type = KwargType::kDoubleList,
       .default_value = Value(std::move(floors)),
       .description = "the floors the setpoint visits in turn, starting at the first (1 to 100 "
                      "entries)",
       .min = -100.0,
       .max = 100.0},
      number("floor_height", defaults.floor_height, 1.0, 10.0, "metres between floors"),
      number("dwell_time", defaults.dwell_time, 0.0, 60.0,
             "seconds at each floor; the load starts changing halfway through"),
      number("boarding_time", defaults.boarding_time, 0.0, 30.0,
             "seconds the passengers of a stop take to cross the doors (the load moves linearly "
             "to the new one; at most half the dwell is used; 0: all at once)"),
      {.name = "setpoint_profile",
       .type = KwargType::kString,
       .default_value = Value("trapezoid"),
       .description = "trapezoid: the setpoint moves on a trapezoidal speed profile; step: it "
                      "jumps to the next floor when the move starts",
       .choices = {"trapezoid", "step"}},
      number("setpoint_speed", defaults.setpoint_speed, 0.1, 5.0,
             "the setpoint's cruise speed between floors, m/s"),
      number("setpoint_acceleration", defaults.setpoint_acceleration, 0.05, 5.0,
             "the setpoint's acceleration and deceleration between floors, m/s^2"),
      number("passenger_mass", defaults.passenger_mass, 0.0, 200.0, "kg per passenger"),
      {.name = "capacity",
       .type = KwargType::kInt,
       .default_value = Value(defaults.capacity),
       .description = "most passengers aboard; the counterweight balances the car half full",
       .min = 0.0,
       .max = 20.0},
      {.name = "stop_passengers",
       .type = KwargType::kDoubleList,
       .default_value = Value(List{}),
       .description = "passengers aboard at the start and after each stop, one whole number in "
                      "[0, capacity] per floor, the same every episode (then the reset option "
                      "'passengers' is refused); empty: drawn at reset from the seed",
       .min = 0.0,
       .max = 20.0},
      number("gear_ratio", defaults.gear_ratio, 1.0, 100.0, "motor turns per sheave turn"),
      {.name = "observation",
       .type = KwargType::kString,
       .default_value = Value("interface"),
       .description = "interface: the 8 values [setpoint, position, velocity, acceleration, min "
                      "torque, max torque, gear ratio, next setpoint]; tracking: those and "
                      "[setpoint - position, setpoint rate - velocity, torque of the last period]",
       .choices = {"interface", "tracking"}},
      {.name = "reward",
       .type = KwargType::kString,
       .default_value = Value("continuous"),
       .description = "continuous: -position_weight * |position error|; rounded: that rounded "
                      "to a whole number (the acceleration penalty is subtracted after)",
       .choices = {"continuous", "rounded"}},
      number("position_weight", defaults.position_weight, 0.0, 1000.0,
             "reward -position_weight * |position error|"),
      number("acceleration_penalty", defaults.acceleration_penalty, 0.0, 1000.0,
             "subtracted from the reward when |acceleration| > acceleration_limit (0: off)"),
      number("acceleration_limit", defaults.acceleration_limit, 0.0, 100.0,
             "m/s^2 above which the penalty applies"),
      number("pid_kp", defaults.pid.kp, 0.0, 10000.0, "reference PID proportional gain, N m per m"),
      number("pid_ki", defaults.pid.ki, 0.0, 10000.0, "reference PID integral gain, N m per m s"),
      number("pid_kd", defaults.pid.kd, 0.0, 10000.0, "reference PID derivative gain, N m per m/s"),
  };
  kwargs.push_back(number("action_limit", defaults.action_limit, 0.5, 50.0,
                          "N m, the action's bound: the torque in mode agent, the correction "
                          "to the PID's in mode residual (the sum is still clipped to +-50)"));
  if (discrete) {
    kwargs.push_back(number("torque_step", 10.0, 0.5, 50.0,
                            "N m between torque levels from -action_limit to action_limit; must "
                            "divide action_limit"));
  }
  return kwargs;
}

ElevatorDriveTrain ElevatorDriveTrainFor(const ElevatorConfig& config) {
  ElevatorDriveTrain drive;
  drive.gear_ratio = config.gear_ratio;
  drive.counterweight_mass =
      drive.car_mass + kCounterweightBalance * config.capacity * config.passenger_mass;
  const auto [lowest, highest] = std::minmax_element(config.floors.begin(), config.floors.end());
  drive.lower_buffer = *lowest * config.floor_height - kOvertravel;
  drive.upper_buffer = *highest * config.floor_height + kOvertravel;
  return drive;
}

absl::StatusOr<ElevatorConfig> ElevatorConfigFromKwargs(const Kwargs& kwargs, bool discrete) {
  const char* id = discrete ? "ElevatorDiscrete-v0" : "Elevator-v0";
  ElevatorConfig config;
  const std::string& mode = kwargs.GetString("mode");
  config.mode = mode == "pid"        ? ElevatorMode::kPid
                : mode == "residual" ? ElevatorMode::kResidual
                                     : ElevatorMode::kAgent;
  config.floors = kwargs.GetDoubleList("floors");
  if (config.floors.empty() || config.floors.size() > kMaxFloors) {
    return absl::InvalidArgumentError(absl::StrCat(id, ": kwarg 'floors' must have 1 to ",
                                                   kMaxFloors, " entries, got ",
                                                   config.floors.size()));
  }
  config.floor_height = kwargs.GetDouble("floor_height");
  config.dwell_time = kwargs.GetDouble("dwell_time");
  config.boarding_time = kwargs.GetDouble("boarding_time");
  config.profile = kwargs.GetString("setpoint_profile") == "step" ? SetpointProfile::kStep
                                                                  : SetpointProfile::kTrapezoid;
  config.setpoint_speed = kwargs.GetDouble("setpoint_speed");
  config.setpoint_acceleration = kwargs.GetDouble("setpoint_acceleration");
  config.passenger_mass = kwargs.GetDouble("passenger_mass");
  config.capacity = static_cast<int>(kwargs.GetInt("capacity"));
  for (double count : kwargs.GetDoubleList("stop_passengers")) {
    if (count != std::trunc(count) || count > config.capacity) {
      return absl::InvalidArgumentError(absl::StrCat(
          id, ": kwarg 'stop_passengers' takes whole numbers in [0, capacity = ", config.capacity,
          "], got ", count));
    }
    config.stop_passengers.push_back(static_cast<int>(count));
  }
  if (!config.stop_passengers.empty() && config.stop_passengers.size() != config.floors.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(id, ": kwarg 'stop_passengers' needs one count per floor (",
                     config.floors.size(), " for 'floors'), got ", config.stop_passengers.size()));
  }
  config.gear_ratio = kwargs.GetDouble("gear_ratio");
  const ElevatorDriveTrain drive = ElevatorDriveTrainFor(config);
  const double max_force = kElevatorMaxTorque * config.gear_ratio / drive.sheave_radius;
  const double max_unbalance =
      (drive.car_mass + config.capacity * config.passenger_mass - drive.counterweight_mass) *
      drive.gravity;
  if (max_unbalance >= max_force) {
    return absl::InvalidArgumentError(
        absl::StrCat(id, ": 50 N m cannot hold the full car: kwargs 'capacity' (", config.capacity,
                     ") x 'passenger_mass' (", config.passenger_mass, " kg) leave ", max_unbalance,
                     " N unbalanced, but 'gear_ratio' ", config.gear_ratio, " gives only ",
                     max_force, " N at the car; lower the load or raise the gear ratio"));
  }
  config.observation = kwargs.GetString("observation") == "tracking"
                           ? ElevatorObservation::kTracking
                           : ElevatorObservation::kInterface;
  config.reward = kwargs.GetString("reward") == "rounded" ? ElevatorReward::kRounded
                                                          : ElevatorReward::kContinuous;
  config.position_weight = kwargs.GetDouble("position_weight");
  config.acceleration_penalty = kwargs.GetDouble("acceleration_penalty");
  config.acceleration_limit = kwargs.GetDouble("acceleration_limit");
  config.pid = {kwargs.GetDouble("pid_kp"), kwargs.GetDouble("pid_ki"), kwargs.GetDouble("pid_kd")};
  config.action_limit = kwargs.GetDouble("action_limit");
  if (discrete) {
    const double step = kwargs.GetDouble("torque_step");
    const double intervals = config.action_limit / step;
    const double whole = std::round(intervals);
    if (whole < 1 || std::abs(intervals - whole) > 1e-9 * whole) {
      return absl::InvalidArgumentError(absl::StrCat(
          id, ": kwarg 'torque_step' must divide 'action_limit' (", config.action_limit,
          " N m) into a whole number of steps, e.g. 10, 5 or 2.5 for 50; got ", step));
    }
    const int k = static_cast<int>(whole);
    for (int i = -k; i <= k; ++i) config.torque_levels.push_back(config.action_limit * i / k);
  }
  return config;
}

}  // namespace gymrpc::envs
