// Pendulum-v1: Gymnasium's inverted-pendulum swing-up
// (gymnasium/envs/classic_control/pendulum.py, 1.x), with the dynamics computed by Bullet.
//
// ## Description
// A rod hangs from a fixed pivot at one end; a motor at the pivot applies a torque. The rod
// starts at a random angle and the goal is to swing it up and keep it upright, its centre of
// mass right above the pivot. In Bullet the rod is a uniform rod (m = 1 kg, l = 1 m: centre of
// mass at l/2, inertia m l^2 / 12 about its centre, so m l^2 / 3 about the pivot) on a revolute
// joint, which makes Bullet's equation of motion Gymnasium's,
//   theta'' = 3 g / (2 l) sin(theta) + 3 / (m l^2) u.
// Theta is measured from upright, positive counter-clockwise (the free end at
// (-l sin theta, l cos theta) with x right and y up), and unbounded (it is not wrapped).
//
// ## Action space
// Box(-2, 2, (1,), float32): the torque u (N m), positive counter-clockwise.
//
// ## Observation space
// Box([-1, -1, -8], [1, 1, 8], (3,), float32): [cos theta, sin theta, theta'] (rad/s).
//
// ## Rewards
// -(angle_normalize(theta)^2 + 0.1 theta'^2 + 0.001 u^2), of the state before the step, with
// angle_normalize wrapping to [-pi, pi) as Gymnasium's ((x + pi) mod 2 pi) - pi. From
// -16.2736044 (upside down at full speed and torque) to 0.
//
// ## Starting state
// theta uniform in [-pi, pi), then theta' uniform in [-1, 1): two draws, as Gymnasium's
// `np_random.uniform(low=-high, high=high)` with high = [pi, 1], so the same seed gives
// Gymnasium's start state. Reset options "x_init" and "y_init" (finite numbers, defaults pi and
// 1) replace the two halves of `high`, as in Gymnasium; any other option is InvalidArgument.
//
// ## Episode end
// Never terminated; truncated after 200 steps (the registry's TimeLimit). No reward threshold.
// Info is always empty.
//
// ## Arguments
// - g (double, 10.0, in [0, 1000]): gravity (m/s^2).
// Each step is Gymnasium's semi-implicit Euler step of dt = 0.05 s, which is Bullet's own
// integrator with one internal step per env step: theta' += theta'' dt, clipped to [-8, 8]
// (max_speed), then theta += theta' dt. When the clip bites, the clipped velocity and the angle
// it gives are written back into Bullet. Trajectories agree with Gymnasium's equations to about
// 1e-12 over 200 steps. The torque is used in double precision, as Gymnasium does under numpy
// 1.x (under numpy 2 it computes u^2 and 3 u / (m l^2) in float32 for a float32 action, a
// difference of about 1e-7).
// Render mode "rgb_array": Gymnasium's 500x500 frame (white background, red rod with round
// ends, black axle; 2.2 m from the centre to each edge) with an arc arrow at the pivot showing
// the last torque (Gymnasium draws an image there), its radius proportional to |u|; drawn in
// pendulum_render.cc.
//
// ## Version history
// - v1: simpler equations, no change in behaviour.
// - v0: initial version.
#ifndef GYMRPC_ENVS_PHYSICS_PENDULUM_H_
#define GYMRPC_ENVS_PHYSICS_PENDULUM_H_

#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "envs/env.h"
#include "envs/kwargs.h"
#include "envs/registry.h"

class btMultiBody;

namespace gymrpc::envs {

class BulletWorld;

EnvSpec PendulumSpec();
absl::StatusOr<std::unique_ptr<Env>> MakePendulum(const Kwargs& kwargs);

// Gymnasium's self.state, in its order.
struct PendulumState {
  double theta = 0.0;      // Angle from upright (rad), positive counter-clockwise.
  double theta_dot = 0.0;  // Angular velocity (rad/s).
};

// Gymnasium's angle_normalize: ((x + pi) mod 2 pi) - pi with numpy's floored modulo.
double PendulumAngleNormalize(double x);

class PendulumEnv final : public EnvBase {
 public:
  explicit PendulumEnv(double g);
  ~PendulumEnv() override;

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override;

  // The state, read back from Bullet.
  PendulumState state() const;
  // Puts the pendulum in any state (for tests and planners), as assigning Gymnasium's
  // env.unwrapped.state does.
  void set_state(const PendulumState& state);

 private:
  ResetResult StartEpisode(const Kwargs& options) override;

  Space observation_space_;
  Space action_space_;
  std::unique_ptr<BulletWorld> world_;
  btMultiBody* body_ = nullptr;   // Owned by world_. Link 0 the rod.
  std::optional<double> last_u_;  // The last torque, for rendering; none since Reset.
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_PENDULUM_H_
