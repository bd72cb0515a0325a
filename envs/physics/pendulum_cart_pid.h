// CascadePid: PendulumCart-v0's built-in controller, the two PIDs of the case study it
// reproduces (one follows the target, one keeps the pole up; see pendulum_cart.h) as a cascade
// of two PidControllers.
//
//   outer (position): theta_ref = clamp(kp e + ki integral(e) + kd de/dt, +-max_angle_reference)
//                     with e = target - x and de/dt = target_velocity - x_dot;
//   inner (angle):    force = clamp(kp (theta - theta_ref) + ki integral(...) + kd theta_dot,
//                     +-max_force).
//
// The inner loop pushes the cart towards the side the pole leans to (error theta - theta_ref,
// rate theta_dot, so a jump of theta_ref gives no derivative kick); the outer loop makes the
// pole lean towards the target, which is what accelerates the cart there (held at a lean theta,
// the cart accelerates at about g tan(theta)). Together the two PD loops are the full-state
// feedback F = Kt theta + Ktd theta_dot + Kx (x - target) + Kxd (x_dot - target_velocity), with
// Kt, Ktd the angle gains and Kx = Kt kp_position, Kxd = Kt kd_position: all positive, the
// cart-pole's known sign pattern. PendulumCart-v0's default gains place the poles of the
// linearised closed loop (see pendulum_cart.h).
#ifndef GYMRPC_ENVS_PHYSICS_PENDULUM_CART_PID_H_
#define GYMRPC_ENVS_PHYSICS_PENDULUM_CART_PID_H_

#include "envs/physics/cart_target.h"
#include "envs/physics/pendulum_cart_model.h"
#include "envs/physics/pid_controller.h"

namespace gymrpc::envs {

struct CascadePidGains {
  PidController::Gains position;     // rad per m, rad per m s, rad s per m
  PidController::Gains angle;        // N per rad, N per rad s, N s per rad
  double max_angle_reference = 0.3;  // rad
};

class CascadePid {
 public:
  // `control_period` in s; the force is clamped to +-max_force (N).
  CascadePid(const CascadePidGains& gains, double control_period, double max_force);

  // Forgets both integrals (call at episode start).
  void Reset();
  // One control step: the force (N, + towards +x) for `state` and `target`.
  double Update(const PendulumCartState& state, const Target& target);
  // The outer loop's last output.
  double angle_reference() const { return angle_reference_; }

 private:
  PidController position_;
  PidController angle_;
  double angle_reference_ = 0.0;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_PENDULUM_CART_PID_H_
