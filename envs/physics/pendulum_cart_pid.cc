#include "envs/physics/pendulum_cart_pid.h"

namespace gymrpc::envs {

CascadePid::CascadePid(const CascadePidGains& gains, double control_period, double max_force)
    : position_(gains.position, control_period, gains.max_angle_reference),
      angle_(gains.angle, control_period, max_force) {}

void CascadePid::Reset() {
  position_.Reset();
  angle_.Reset();
  angle_reference_ = 0.0;
}

double CascadePid::Update(const PendulumCartState& state, const Target& target) {
  angle_reference_ = position_.Update(target.position - state.x, target.velocity - state.x_dot);
  return angle_.Update(state.theta - angle_reference_, state.theta_dot);
}

}  // namespace gymrpc::envs
