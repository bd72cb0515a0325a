// PendulumCart-v0: an inverted pendulum on a cart that follows a moving target while pushes hit
// the pole's tip. It reproduces the first case study of *Reinforcement Learning for Control of
// Mechatronic Systems* (master's thesis, Università Politecnica delle Marche, with Siemens
// Digital Industries Software), section 3.1: a PID-controlled Amesim model, then Q-learning in
// place of and beside the PID.
//
// ## Description
// A cart runs on a straight, frictionless rail of finite length and carries a pole on a hinge: a
// uniform rod with a point mass at its tip. The cart must follow a target that moves along the
// rail while keeping the pole upright, and every few seconds a 20 N horizontal push (the case
// study's disturbance) hits the tip mass for 0.1 s. The force on the cart comes from the agent,
// from a built-in PID controller, or from both (`mode`): the three configurations the case
// study compares, "PID on, RL off", "PID off, RL on" and residual reinforcement learning.
//
// Physics is Bullet's (a btMultiBody: prismatic cart, revolute pole of rod and tip mass; see
// pendulum_cart_model.h), stepped at 10 ms, 2 internal steps per 0.02 s control step; the
// forces are held constant over a control step.
//
// Physical constants (defaults) and why: cart 1 kg, rod 0.2 kg, tip 2 kg, pole 1 m, rail 6 m,
// max force 50 N, gravity 9.81 m/s^2, no friction. The push is an impulse of 20 N x 0.1 s =
// 2 N s at the tip; on the free cart-pole it adds 3.6 rad/s to the pole with a 0.5 kg tip,
// 1.9 rad/s with 1 kg and 1.0 rad/s with 2 kg (the tip mass decides, not the cart's: the push
// acts on the pole), and the cart must run under the pole to catch it. With 2 kg the PID below
// holds every push within 20 degrees, the cart within ~0.75 m of its course and the force
// within 37 N (50 N only at a square target's jumps). With the same gains and a 1 kg tip the
// force saturates and the cart strays 1.4 m; with 0.5 kg the cart runs off the rail in every
// episode. A 6 m rail leaves room for a 1 m target amplitude plus that excursion. The angle
// limit (45 degrees) is far wider than CartPole's 12, so a knocked pole can be recovered.
//
// ## Action space
// Box(-max_force, max_force, (1,), float32): the agent's force on the cart in N, + towards +x.
//   mode "agent":    the force applied is the action.
//   mode "pid":      the force applied is the PID's; the action is ignored (it must still be in
//                    the action space), for baseline evaluation.
//   mode "residual": the force applied is clamp(pid + action, -max_force, max_force): the
//                    actuator's limit holds for the sum, as for one real motor.
// The PID runs every step in every mode (in "agent" mode only its output is unused), so
// info["pid_force"] always says what it would do.
//
// ## Observation space
// Box(low, high, (6,), float32); values beyond a bound are clipped to it:
//   0 pole angle theta, rad, 0 upright, + when the tip leans towards +x; wrapped to [-pi, pi]
//     (bounds +-pi; the episode ends long before);
//   1 angular velocity, rad/s, bounds +-20;
//   2 cart position error x - target, m, bounds +-rail_length (while running |error| <=
//     rail_length / 2 + target_amplitude);
//   3 cart velocity, m/s, bounds +-20;
//   4 target position, m, bounds +-rail_length / 2;
//   5 target velocity, m/s, bounds +-20 (0 for square and fixed targets).
//
// ## Rewards
// Computed on the state after the step, with target and error at the new time.
//   "band" (the case study's): +1 when |theta| <= band_angle and |x - target| <= band_position,
//     else 0. The baseline agents are compared against, mode "pid" with the other defaults,
//     returns 1002.5 of 1500 on average over seeds 0-9 (tests/unit/pendulum_cart_test.cc): it
//     leaves the band after each push and lags the sine.
//   "tracking": -(tracking_angle_weight theta^2 + tracking_position_weight (x - target)^2 +
//     tracking_force_weight (F / max_force)^2), F the applied force; a terminating step also
//     costs tracking_termination_penalty, so that falling is never cheaper than going on (the
//     default 100 equals 1500 steps at 0.18 rad and 0.18 m off).
//
// ## Starting state
// Cart at rest at the target's start (0 for sine and fixed, +target_amplitude for square); pole
// angle and angular velocity (in rad and rad/s) each uniform on [-initial_angle_range,
// initial_angle_range]. Draws, in order: the angle, the angular velocity, then the disturbance
// schedule's (cart_target.h: the first gap on reset; at each push its sign when random, then
// the next gap). Reset options: "initial_angle" (rad, |.| < angle_limit) and
// "initial_angular_velocity" (rad/s) replace the drawn values (which are still drawn, so the
// disturbances stay those of the seed); any other option is InvalidArgument.
//
// ## Episode end
// Terminated when |theta| > angle_limit or the cart leaves the rail (|x| > rail_length / 2).
// Truncated after 1500 steps = 30 s (the registered TimeLimit; max_episode_steps overrides it).
//
// ## Information
// reset() and step() return {"pid_force": the PID's force (N) for the step, "applied_force":
// the force on the cart (N), "target": the target position (m, after the step),
// "angle_reference": the PID's outer-loop output (rad), "disturbance": the push on the tip
// during the step (N, signed; 0 between pushes)}; all 0 on reset except "target".
//
// ## The built-in PID
// A cascade (pendulum_cart_pid.h): the position loop turns the position error into a pole angle
// reference (limited to +-pid_max_angle_reference), the angle loop turns the angle error into
// the force. Default gains: angle kp 230 N/rad, kd 58 N s/rad; position kp 0.19 rad/m, kd
// 0.18 rad s/m; no integral terms (they slowed the tracking without removing the sine's lag).
// Design: together the loops are full-state feedback, and the default gains (rounded from the
// design) place the linearised closed loop's poles of the default model at s^2 + 14 s + 100 (the
// angle loop, 10 rad/s, damping 0.7) and s^2 + 3.2 s + 4 (the position loop, 2 rad/s, damping 0.8),
// the position loop kept below the 3.2 rad/s right-half-plane zero sqrt(g S / J) (S, J: the pole's
// first and second moments of mass about the hinge) that the cart-pole puts on the cart's response
// (to move right it must first swing left). Following a 1 m sine of period 10 s, it lags by 0.13 m
// RMS without pushes: the small position error the case study reports for its PID, which leaves
// an agent something to improve on. The gains suit the default masses;
// change them with the model.
//
// ## Arguments
// | kwarg                        | type   | default  | meaning                                   |
// |------------------------------|--------|----------|-------------------------------------------|
// | mode                         | string | "agent"  | "agent", "pid" or "residual" (above)      |
// | max_force                    | double | 50       | actuator limit, N; the action bound       |
// | rail_length                  | double | 6        | m, centred on 0                           |
// | angle_limit                  | double | 0.785398 | rad (45 degrees); termination beyond it   |
// | cart_mass                    | double | 1        | kg                                        |
// | rod_mass                     | double | 0.2      | kg, the uniform rod without the tip       |
// | tip_mass                     | double | 2        | kg, point mass where the pushes land      |
// | pole_length                  | double | 1        | m, hinge to tip                           |
// | target                       | string | "sine"   | "sine", "square" or "fixed" (at 0)        |
// | target_amplitude             | double | 1        | m, below rail_length / 2                  |
// | target_period                | double | 10       | s                                         |
// | disturbance_force            | double | 20       | N; 0 disables the pushes                  |
// | disturbance_duration         | double | 0.1      | s, rounded to whole control steps         |
// | disturbance_interval         | double | 3        | s, mean gap between push starts           |
// | disturbance_jitter           | double | 0.5      | gaps uniform on interval * [1 -+ jitter]  |
// | disturbance_sign             | string | "random" | "random", "positive" or "alternate"       |
// | pid_angle_kp / _ki / _kd     | double | 230/0/58 | angle loop, N/rad, N/(rad s), N s/rad     |
// | pid_position_kp / _ki / _kd  | double | .19/0/.18| position loop, rad/m, rad/(m s), rad s/m  |
// | pid_max_angle_reference      | double | 0.3      | rad, limit of the angle reference         |
// | reward                       | string | "band"   | "band" or "tracking" (above)              |
// | band_angle                   | double | 0.1      | rad                                       |
// | band_position                | double | 0.25     | m                                         |
// | tracking_angle_weight        | double | 1        | per rad^2                                 |
// | tracking_position_weight     | double | 1        | per m^2                                   |
// | tracking_force_weight        | double | 0.01     | per (force / max_force)^2                 |
// | tracking_termination_penalty | double | 100      | extra cost of a terminating step          |
// | initial_angle_range          | double | 0.05     | rad and rad/s, below angle_limit          |
// Bounds are in PendulumCartKwargs() (pendulum_cart_config.h). Cross-field rules: target_amplitude
// < rail_length / 2; disturbance_interval * (1 - disturbance_jitter) >= disturbance_duration while
// disturbance_force > 0 (pushes never overlap); initial_angle_range < angle_limit.
// Render mode: "rgb_array", 600x400 frames: rail with end stops, cart, pole, tip mass, the
// target as a green marker on the rail, and a red arrow at the tip while a push acts.
//
// ## Version history
// v0: initial version.
#ifndef GYMRPC_ENVS_PHYSICS_PENDULUM_CART_H_
#define GYMRPC_ENVS_PHYSICS_PENDULUM_CART_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "envs/env.h"
#include "envs/kwargs.h"
#include "envs/physics/cart_target.h"
#include "envs/physics/pendulum_cart_config.h"
#include "envs/physics/pendulum_cart_model.h"
#include "envs/physics/pendulum_cart_pid.h"
#include "envs/registry.h"

namespace gymrpc::envs {

EnvSpec PendulumCartSpec();
absl::StatusOr<std::unique_ptr<Env>> MakePendulumCart(const Kwargs& kwargs);

class PendulumCartEnv final : public EnvBase {
 public:
  static constexpr double kControlPeriod = 0.02;  // s

  explicit PendulumCartEnv(const PendulumCartConfig& config);

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override;

  // The state as Bullet has it (for tests and plots).
  PendulumCartState state() const { return model_.State(); }
  const PendulumCartConfig& config() const { return config_; }

 private:
  absl::Status CheckResetOptions(const Kwargs& options) const override;
  ResetResult StartEpisode(const Kwargs& options) override;
  Tensor Observation(const PendulumCartState& s, const Target& target) const;
  double Reward(const PendulumCartState& s, const Target& target, double force,
                bool terminated) const;

  PendulumCartConfig config_;
  Space observation_space_;
  Space action_space_;
  PendulumCartModel model_;
  TargetTrajectory trajectory_;
  DisturbanceSchedule disturbance_;
  CascadePid pid_;
  int64_t step_ = 0;
  double last_disturbance_ = 0.0;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_PENDULUM_CART_H_
