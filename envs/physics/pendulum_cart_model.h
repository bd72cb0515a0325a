// PendulumCartModel: the Bullet body of PendulumCart-v0, a cart on a horizontal rail carrying an
// inverted pole (a uniform rod with a point mass at its tip) on a frictionless hinge.
//
// One btMultiBody with a fixed base (the rail) and two links: the cart on a prismatic joint
// along world x, and the pole on a revolute joint about world y at the cart's centre. The pole
// is one rigid link, the uniform rod and the tip mass at its end together: their combined mass
// at their common centre of mass, with their combined inertia about it. (A separate tip link
// fixed to the rod moves identically and cost a fifth more a step.) The angle is 0 upright and
// positive when the tip leans towards +x. The rail's length is not a joint limit: leaving it
// ends the episode (the env checks it).
//
// A force on the cart acts along the rail; a horizontal force on the tip (the disturbance) acts
// at the pole's end, applied as that force at the pole's centre of mass plus its moment about it.
// Both hold for the whole of each internal step, and the state is Bullet's, read back from the
// joints.
#ifndef GYMRPC_ENVS_PHYSICS_PENDULUM_CART_MODEL_H_
#define GYMRPC_ENVS_PHYSICS_PENDULUM_CART_MODEL_H_

#include "envs/physics/bullet_world.h"

namespace gymrpc::envs {

struct PendulumCartParams {
  double cart_mass = 1.0;    // kg
  double rod_mass = 0.2;     // kg, uniform along the pole
  double tip_mass = 2.0;     // kg, a point at the pole's end
  double pole_length = 1.0;  // m, hinge to tip
  double gravity = 9.81;     // m/s^2
  // s, Bullet's fixed step, 2 per 0.02 s control step. Semi-implicit Euler is first order: over
  // a control step under the PID its angle and position stay within 3e-3 (rad, m) of the exact
  // motion, against 3e-4 at 1 ms, and the PID baseline's band return (pendulum_cart.h) is 1002.5
  // against 1000.6 at 1 ms; 1 ms cost nine times as much.
  double internal_time_step = 0.01;
};

struct PendulumCartState {
  double x = 0.0;          // cart position along the rail, m
  double x_dot = 0.0;      // m/s
  double theta = 0.0;      // pole angle from upright, rad, positive towards +x
  double theta_dot = 0.0;  // rad/s
};

class PendulumCartModel {
 public:
  explicit PendulumCartModel(const PendulumCartParams& params);

  const PendulumCartParams& params() const { return params_; }

  // Puts the body in `state` (joint positions and velocities), forgetting any applied force.
  void SetState(const PendulumCartState& state);
  // The joint state as Bullet has it.
  PendulumCartState State() const;

  // Advances by `duration` (a whole number of internal steps) with `cart_force` (N, along +x) on
  // the cart and `tip_force` (N, along +x) on the tip mass, both constant over the interval.
  void Step(double duration, double cart_force, double tip_force);

 private:
  PendulumCartParams params_;
  BulletWorld world_;
  btMultiBody* body_ = nullptr;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_PENDULUM_CART_MODEL_H_
