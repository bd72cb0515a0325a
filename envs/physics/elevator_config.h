// The keyword arguments of Elevator-v0 and ElevatorDiscrete-v0 (declared with type, default,
// bounds and meaning), their translation into a validated ElevatorConfig with the cross-field
// rules (1 to 100 floors; 50 N m must hold the full car; torque_step must divide
// action_limit), and the drive train a config gives.
#ifndef GYMRPC_ENVS_PHYSICS_ELEVATOR_CONFIG_H_
#define GYMRPC_ENVS_PHYSICS_ELEVATOR_CONFIG_H_

#include <vector>

#include "absl/status/statusor.h"
#include "common/env_spec.h"
#include "envs/kwargs.h"
#include "envs/physics/elevator_model.h"
#include "envs/physics/floor_schedule.h"
#include "envs/physics/pid_controller.h"

namespace gymrpc::envs {

// N m, the motor's limit, whatever the action's bound.
inline constexpr double kElevatorMaxTorque = 50.0;

enum class ElevatorMode { kAgent, kPid, kResidual };

// How the position error becomes the reward: -position_weight * |error| (continuous), or that
// rounded to the nearest whole number (rounded, what the DQN code of the elevator study in
// *Reinforcement Learning for Control of Mechatronic Systems*, section 3.2.2, computes).
enum class ElevatorReward { kContinuous, kRounded };

// What the agent observes: the interface block's inputs and the next setpoint (interface), or
// those and what a tracking controller works from (tracking: the position error, the velocity
// error and the torque of the last period).
enum class ElevatorObservation { kInterface, kTracking };

// Everything the environments read from their kwargs; the defaults are the kwargs' defaults.
struct ElevatorConfig {
  ElevatorMode mode = ElevatorMode::kAgent;
  std::vector<double> floors = {0, 4, 0, 1, 3};
  double floor_height = 3.0;
  double dwell_time = 5.0;
  // s for the passengers of a stop to cross the doors (at most half the dwell is used).
  double boarding_time = 2.0;
  SetpointProfile profile = SetpointProfile::kTrapezoid;
  double setpoint_speed = 1.0;
  double setpoint_acceleration = 0.5;
  double passenger_mass = 75.0;
  int capacity = 8;
  // Passengers aboard at the start and after each stop, one per floor, the same every episode;
  // empty: drawn at reset from the seed.
  std::vector<int> stop_passengers;
  double gear_ratio = 20.0;
  ElevatorObservation observation = ElevatorObservation::kInterface;
  ElevatorReward reward = ElevatorReward::kContinuous;
  double position_weight = 10.0;
  double acceleration_penalty = 0.0;
  double acceleration_limit = 1.0;
  PidController::Gains pid = {800.0, 1200.0, 120.0};
  // The action's bound, N m (the torque, or the correction in residual mode).
  double action_limit = 50.0;
  // Discrete torque levels; empty for the continuous Box action.
  std::vector<double> torque_levels;
};

// The declared kwargs, with ElevatorConfig's defaults; ElevatorDiscrete-v0 adds torque_step.
std::vector<KwargSpec> ElevatorKwargs(bool discrete);

// The config of parsed kwargs; InvalidArgument naming the kwargs for a cross-field rule broken.
absl::StatusOr<ElevatorConfig> ElevatorConfigFromKwargs(const Kwargs& kwargs, bool discrete);

// The drive train of `config`: its gear ratio, a counterweight that balances the car half full,
// buffers 1 m beyond the extreme floors.
ElevatorDriveTrain ElevatorDriveTrainFor(const ElevatorConfig& config);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_ELEVATOR_CONFIG_H_
