// CartPole-v1: Gymnasium's cart-pole (gymnasium/envs/classic_control/cartpole.py, 1.x), with
// the dynamics computed by Bullet (or, with physics="gymnasium", by Gymnasium's own equations).
//
// ## Description
// A pole is attached by an un-actuated hinge to a cart that moves along a frictionless track
// (Barto, Sutton and Anderson, "Neuronlike Adaptive Elements That Can Solve Difficult Learning
// Control Problems", 1983). The pole starts nearly upright; the goal is to keep it up by pushing
// the cart left or right. In Bullet the cart (1.0 kg) is a link on a prismatic joint along x and
// the pole a uniform rod (0.1 kg, 1.0 m long, so half-length 0.5 m, inertia m L^2 / 12 about its
// centre and m L^2 / 3 about the hinge) on a revolute joint at the cart's centre; gravity is
// 9.8 m/s^2. With that rod Bullet's equations of motion are exactly Gymnasium's (its 4/3 factor
// is the rod's inertia about the hinge over m l^2).
//
// ## Action space
// Discrete(2): 0 pushes the cart left (-10 N), 1 right (+10 N), for one step of tau = 0.02 s.
// With `continuous`: Box(-1, 1, (1,), float32), the force 10 N * action.
//
// ## Observation space
// Box(-high, high, (4,), float32) with high = [4.8, inf, 0.41887903, inf] (Gymnasium 1.x's
// vector: twice the termination thresholds for the positions, no bound on the velocities), so
// the space compares equal to Gymnasium's:
// [cart position x (m), cart velocity (m/s), pole angle theta (rad from upright, positive with
// the pole leaning towards +x), pole angular velocity (rad/s)]. Pushing right (+x) makes the
// pole's angular velocity decrease.
//
// ## Rewards
// +1 for every step, including the terminating one. With `sutton_barto_reward`: 0 for every
// step and -1 for the terminating one. (Steps after termination, which the registry's
// OrderEnforcing refuses, give Gymnasium's 0, or -1 with sutton_barto_reward.)
//
// ## Starting state
// Each of the four state values uniform in [-0.05, 0.05), drawn in that order as Gymnasium's
// `np_random.uniform(low, high, size=(4,))`: the same seed gives Gymnasium's start state. Reset
// options (Gymnasium's maybe_parse_reset_bounds): "low" and "high" (finite numbers, defaults
// -0.05 and 0.05, low <= high) replace the bounds; any other option is InvalidArgument.
//
// ## Episode end
// Terminated when |x| > 2.4 or |theta| > 12 degrees (0.2094 rad); truncated after 500 steps
// (the registry's TimeLimit). Reward threshold 475. Info is always empty.
//
// ## Arguments
// - kinematics_integrator (string, "euler"): "euler" is Gymnasium's default explicit Euler:
//   the velocities come from Bullet's step (v + tau * a) and the positions advance by tau times
//   the velocities before the step, then are written back into Bullet. "semi-implicit euler"
//   takes Bullet's own step as it is (velocities first, positions with the new velocities),
//   which is Gymnasium's other option. Bullet takes one internal step of tau per env step, so
//   trajectories agree with Gymnasium's equations (to about 1e-15 over 50 steps); random-action
//   episodes end on the same step, but a balancing policy amplifies the last-bit differences
//   into a different episode after 100-200 steps.
// - physics (string, "bullet"): "bullet" steps the cart and pole in Bullet as described above;
//   "gymnasium" evaluates Gymnasium's own equations in its order of operations, in float64
//   (cart_pole_equations.h), so that trajectories equal Gymnasium's bit for bit for whole
//   episodes, balanced ones included, with either integrator.
// - continuous (bool, false): the Box action above instead of Discrete(2).
// - sutton_barto_reward (bool, false): Gymnasium 1.0's reward of the original paper.
// Of these only sutton_barto_reward is a gymnasium.make keyword; kinematics_integrator is an
// attribute of Gymnasium's env, and continuous and physics are ours.
// Render mode "rgb_array": Gymnasium's 600x400 frame (white background, black track line and
// cart, brown pole, blue-grey axle; 125 pixels per metre), drawn in cart_pole_render.cc.
//
// ## Version history
// - v1: max_episode_steps 500, reward threshold 475; sutton_barto_reward (Gymnasium 1.0.0a2).
// - v0: initial version (200 steps).
#ifndef GYMRPC_ENVS_PHYSICS_CART_POLE_H_
#define GYMRPC_ENVS_PHYSICS_CART_POLE_H_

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

EnvSpec CartPoleSpec();
absl::StatusOr<std::unique_ptr<Env>> MakeCartPole(const Kwargs& kwargs);

// Gymnasium's self.state, in its order.
struct CartPoleState {
  double x = 0.0;          // Cart position (m).
  double x_dot = 0.0;      // Cart velocity (m/s).
  double theta = 0.0;      // Pole angle from upright (rad), positive leaning towards +x.
  double theta_dot = 0.0;  // Pole angular velocity (rad/s).
};

enum class CartPoleIntegrator { kEuler, kSemiImplicitEuler };

// What computes a step: Bullet's multibody, or Gymnasium's equations as Gymnasium evaluates them.
enum class CartPolePhysics { kBullet, kGymnasium };

class CartPoleEnv final : public EnvBase {
 public:
  CartPoleEnv(CartPoleIntegrator integrator, bool continuous, bool sutton_barto_reward,
              CartPolePhysics physics = CartPolePhysics::kBullet);
  ~CartPoleEnv() override;

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  absl::StatusOr<StepResult> Step(const Tensor& action) override;
  absl::StatusOr<RenderFrame> Render() override;

  // The state, read back from Bullet (with Gymnasium's physics, the state it steps).
  CartPoleState state() const;
  // Puts the cart and pole in any state (for tests and planners), as assigning Gymnasium's
  // env.unwrapped.state does.
  void set_state(const CartPoleState& state);

 private:
  absl::Status CheckResetOptions(const Kwargs& options) const override;
  ResetResult StartEpisode(const Kwargs& options) override;
  // Bullet's step from `before` (the state in Bullet) with `force`, by integrator_; returns
  // the state after it, written back into Bullet.
  CartPoleState BulletStep(const CartPoleState& before, double force);

  CartPoleIntegrator integrator_;
  CartPolePhysics physics_;
  // The state with Gymnasium's physics, which does not use Bullet.
  CartPoleState gymnasium_state_;
  bool continuous_;
  bool sutton_barto_reward_;
  Space observation_space_;
  Space action_space_;
  std::unique_ptr<BulletWorld> world_;
  btMultiBody* body_ = nullptr;  // Owned by world_. Link 0 the cart, link 1 the pole.
  bool terminated_ = false;      // Gymnasium's steps_beyond_terminated is not None.
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_CART_POLE_H_
