// Elevator-v0 and ElevatorDiscrete-v0: an electromechanical elevator, the second case study of
// *Reinforcement Learning for Control of Mechatronic Systems* (master's thesis, Università
// Politecnica delle Marche, with Siemens Digital Industries Software), section 3.2, with the
// drive train in Bullet.
//
// ## Description
// An electric motor turns a shaft, a gearbox and a traction sheave; the rope over the sheave
// carries the car on one side and a counterweight on the other (envs/physics/elevator_model.h
// has the Bullet model). The motor torque is the control. The car must follow a position
// setpoint through the floor sequence 0 -> 4 -> 0 -> 1 -> 3 (3 m floors) over 70 s while its
// load changes at every stop, as passengers leave and board, so the torque that holds it still
// changes too. Setpoint timing and passenger draws are in envs/physics/floor_schedule.h:
// dwell_time at each floor (the load starts changing halfway through, as the passengers cross
// the doors over boarding_time), moves on a trapezoidal speed
// profile (setpoint_speed, setpoint_acceleration), or steps that jump at the start of each
// move. With the defaults the moves 0->4, 4->0, 0->1, 1->3 take 14, 14, 5 and 8 s; the setpoint
// reaches floor 3 at 61 s and holds it; the loads start changing at 21.5, 40.5, 50.5 and 63.5 s.
//
// Drive train (defaults), chosen so that 50 N m lifts a full car at about 1 m/s^2:
//   motor inertia J_m = 0.01 kg m^2, gear ratio N = 20, sheave radius r = 0.2 m and inertia
//   J_s = 1 kg m^2 (a 50 kg disc), empty car 500 kg, capacity 8 passengers of 75 kg,
//   counterweight = car + half the rated load = 800 kg, g = 9.81 m/s^2.
//   Rope force per N m of motor torque: N / r = 100 N, so +-50 N m is +-5000 N at the car.
//   Reflected inertia: J_m (N/r)^2 + J_s / r^2 = 100 + 25 = 125 kg, so the moving mass is
//   M = 500 + load + 800 + 125 = 1425 kg (empty) to 2025 kg (600 kg aboard).
//   Unbalanced weight (500 + load - 800) g: -2943 N empty, 0 with 4 passengers, +2943 N full,
//   so holding the car takes -29.43 to +29.43 N m.
//   x'' = (100 T - (load - 300) g) / M: full car, +50 N m -> +1.016 m/s^2 (the design point)
//   and -50 N m -> -3.923; empty car, -50 N m -> -1.444 and +50 N m -> +5.574; half full
//   (balanced) +-2.899. Bullet reproduces these to 1e-4 (tests/unit/elevator_test.cc).
//
// ## Action space
// Elevator-v0: Box(-L, L, (1,), float32), the motor torque in N m (positive lifts the car),
// L = action_limit (50 by default, the motor's limit).
// ElevatorDiscrete-v0: Discrete(2 * L / torque_step + 1), action i is the torque
// -L + i * torque_step: 11 levels [-50, -40, ..., 50] for the default 10 N m, 21 for 5 N m, as
// the case study's DQN agents used.
// In mode "pid" the action is ignored (any valid action will do); in mode "residual" it is
// added to the PID torque and the sum clipped to [-50, 50]. A residual agent usually wants a
// small L: the PID already holds the car within millimetres, and with L = 50 an untrained
// actor's corrections are as large as the whole command (residual policy learning bounds its
// corrections the same way).
//
// ## Observation space
// Box(float32, (8,)) with observation "interface" (the default): the seven inputs of the case
// study's interface block, and the next setpoint:
//   0 setpoint (m), in [lowest, highest] floor height
//   1 car position: height of the car floor (m), in [lower_buffer - 0.5, upper_buffer + 0.5]
//     (the buffers are 1 m beyond the lowest and highest floors; the 0.5 m is headroom for the
//     buffer constraint's compliance, which in practice is under a millimetre)
//   2 car velocity (m/s, up positive), unbounded
//   3 car acceleration (m/s^2): (v - v_previous) / 0.1 over the last control period, which is
//     the instantaneous acceleration while torque and load are constant in the period;
//     unbounded (0 after reset)
//   4 minimum torque, always -50 (N m)    5 maximum torque, always 50 (N m)
//   6 gear ratio, always gear_ratio
//   7 the setpoint at the next control step (t + 0.1 s), in the setpoint's bounds; with the
//     current one it gives the setpoint's rate
// Box(float32, (11,)) with observation "tracking": those eight, then what a tracking controller
// works from, so that a policy need not learn to subtract two numbers of metres to resolve
// centimetres:
//   8 position error setpoint - position (m)
//   9 velocity error: the setpoint's rate - the car velocity (m/s), unbounded
//   10 the torque applied over the last period (N m, in [-50, 50]; 0 after reset): with the
//     acceleration it answered with, it tells the load the car carries
//
// ## Rewards
// -position_weight * |position - setpoint| after the step (the case study's -10 |x - x_sp|),
// rounded to a whole number with reward "rounded" (the case study's DQN code computes
// -round(10 |x - x_sp|)), minus acceleration_penalty when |acceleration| > acceleration_limit
// (section 3.2.3 adds -10 above 1 m/s^2; the code that comes with it uses -5). The penalty is
// off by default (0).
//
// ## Starting state
// The car at rest at floors[0]; passengers aboard uniform on {0..capacity} (or the reset option
// "passengers", an integer in [0, capacity]); the passengers at every later stop are drawn at
// reset too, so the loads depend on the seed only. With the kwarg stop_passengers the counts of
// every stop are fixed instead, the same every episode, and nothing is drawn. No other reset
// option is accepted. The drive
// weighs the load before it starts: the reference PID's integral starts at the torque that holds
// the car, so in modes pid and residual the car does not lurch in the first period.
//
// ## Episode end
// Never terminated; truncated after 700 steps of 0.1 s = 70 s (the registry's TimeLimit; the
// case study's episode length T = 70 s). Reward threshold: none.
//
// ## Information
// reset() and step() return {"pid_torque": what the reference PID commands this step (0 on
// reset), "torque": the torque applied (0 on reset), "load": kg aboard (passengers crossing the
// doors count in proportion), "passengers" (the count aboard once the stop's boarding is done, from
// its start), "floor_index": index in floors of the floor being dwelt at or moved to,
// "target_floor": floors[floor_index], "time": s since reset}.
//
// ## Arguments
// Declared, and checked together, in elevator_config.h.
// - mode (string, "agent"): "agent" (the action is the torque), "pid" (the reference PID on the
//   position, limited to +-50 N m, drives; the action is ignored) or "residual" (PID + action).
//   The PID: T = kp e + ki integral(e) + kd e', with e = setpoint - position and e' = the
//   setpoint's rate minus the velocity (so a step setpoint gives no derivative kick), and no
//   integration while saturated. It runs in every mode, so info["pid_torque"] is the baseline's
//   command in the agent's state.
// - floors (list of double, [0, 4, 0, 1, 3], each in [-100, 100], 1 to 100 entries)
// - floor_height (double, 3, in [1, 10]): metres between floors
// - dwell_time (double, 5, in [0, 60]): seconds at each floor before leaving
// - boarding_time (double, 2, in [0, 30]): seconds a stop's passengers take to cross the doors;
//   the load moves linearly from the old to the new over it (at most half the dwell, so it is
//   whole before the car leaves; 0: at once). All at once, a load step jolts the car at up to
//   2.9 m/s^2 before any controller can answer.
// - setpoint_profile (string, "trapezoid"): "trapezoid" or "step"
// - setpoint_speed (double, 1, in [0.1, 5]) m/s and setpoint_acceleration (double, 0.5, in
//   [0.05, 5]) m/s^2: the trapezoid's cruise speed and ramps (they also time the step profile)
// - passenger_mass (double, 75, in [0, 200]) kg and capacity (int, 8, in [0, 20]) passengers;
//   the counterweight balances the car half full
// - stop_passengers (list of double, [], whole numbers in [0, capacity], one per floor): the
//   passengers aboard at the start and after each stop, fixed; empty: drawn from the seed
// - gear_ratio (double, 20, in [1, 100]); 50 N m must hold the full car: 50 gear_ratio / 0.2 >
//   capacity passenger_mass g / 2, else InvalidArgument
// - observation (string, "interface"): "interface" or "tracking" (above)
// - reward (string, "continuous"): "continuous" or "rounded" (above)
// - position_weight (double, 10, in [0, 1000]); acceleration_penalty (double, 0, in [0, 1000]);
//   acceleration_limit (double, 1, in [0, 100]) m/s^2
// - pid_kp (double, 800), pid_ki (double, 1200), pid_kd (double, 120), each in [0, 10000]:
//   N m per m, per m s and per m/s. kd is kept below M / (100 dt) (142 for the empty car),
//   above which the sampled derivative term alternates sign every step.
// - action_limit (double, 50, in [0.5, 50]): L above, N m
// - ElevatorDiscrete-v0 only: torque_step (double, 10, in [0.5, 50]); L / torque_step must be a
//   whole number, else InvalidArgument naming torque_step
// With the defaults the PID mode returns -15.78 on average over seeds 0-9 (from -20.1 to -12.8;
// it stays within 0.021 m of each floor through every dwell, load changes included, and its
// acceleration stays under 0.91 m/s^2): the
// baseline agents are compared against.
//
// ## The case study's set-up
// The defaults draw new loads every episode, which asks a policy to hold any load at any stop:
// a harder task than the case study's, and the one a user of an elevator wants solved. The case
// study's own environment had one car mass per stop, the same in every episode, a fixed start
// and its rewards; these kwargs give it (the masses are not published, so the counts are ours,
// chosen to need every holding torque from -22 to +29 N m, balanced at 4 aboard):
//   stop_passengers=[2,6,1,8,4]                              fixed loads, fixed start
//   reward=rounded                                          its DQN code's -round(10 |e|)
//   acceleration_penalty=10 (or 5), acceleration_limit=1    section 3.2.3's penalty
//   torque_step=10 (11 levels) or 5 (21 levels)             ElevatorDiscrete-v0, its DQN grid
// DDPG in the case study used the continuous reward and the continuous action (Elevator-v0).
// Its observation stacked two steps of the interface block's inputs: gymrpc-train
// --frame_stack=2.
//
// Render mode "rgb_array": a 600x400 frame of the shaft (grey) with a line per floor and one
// tick per floor above the lowest, the car (blue, its floor at its position), the counterweight
// (dark grey), the rope over the sheave (its spoke turns with it), the motor, and the setpoint
// (a red marker on the shaft wall); layout in envs/physics/elevator_render.h.
//
// ## Version history
// - v0: initial version.
#ifndef GYMRPC_ENVS_PHYSICS_ELEVATOR_H_
#define GYMRPC_ENVS_PHYSICS_ELEVATOR_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "envs/env.h"
#include "envs/kwargs.h"
#include "envs/physics/elevator_config.h"
#include "envs/physics/elevator_model.h"
#include "envs/physics/floor_schedule.h"
#include "envs/physics/pid_controller.h"
#include "envs/registry.h"

namespace gymrpc::envs {

EnvSpec ElevatorSpec();
EnvSpec ElevatorDiscreteSpec();
absl::StatusOr<std::unique_ptr<Env>> MakeElevator(const Kwargs& kwargs);
absl::StatusOr<std::unique_ptr<Env>> MakeElevatorDiscrete(const Kwargs& kwargs);

class ElevatorEnv final : public EnvBase {
 public:
  // s between the agent's actions: the case study's communication_time.
  static constexpr double kControlPeriod = 0.1;

  explicit ElevatorEnv(ElevatorConfig config);

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override;

  // The drive train the kwargs give (buffers 1 m beyond the extreme floors).
  const ElevatorDriveTrain& drive() const { return drive_; }
  const FloorSchedule& schedule() const { return schedule_; }
  // This episode's passengers (after a Reset).
  const PassengerSchedule& passengers() const { return *passengers_; }
  // The Bullet model (after a Reset), for tests.
  const ElevatorModel& model() const { return *model_; }

 private:
  absl::Status CheckResetOptions(const Kwargs& options) const override;
  ResetResult StartEpisode(const Kwargs& options) override;
  std::string id() const;
  double LoadAt(double time) const;  // kg aboard at `time` (s since reset).
  // The motor torque that holds the car still with `load` kg aboard.
  double HoldingTorque(double load) const;
  Tensor Observation() const;
  Struct Info(double pid_torque, double torque) const;

  ElevatorConfig config_;
  ElevatorDriveTrain drive_;
  FloorSchedule schedule_;
  Space observation_space_;
  Space action_space_;
  PidController pid_;
  std::unique_ptr<ElevatorModel> model_;
  std::optional<PassengerSchedule> passengers_;
  int64_t steps_ = 0;  // Control steps since reset; the time is steps_ * kControlPeriod.
  double acceleration_ = 0.0;
  double last_torque_ = 0.0;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_ELEVATOR_H_
