#include "envs/physics/cart_pole_equations.h"

#include <cmath>

namespace gymrpc::envs {
namespace {

// Gymnasium's attributes, with its derived ones computed as it computes them.
constexpr double kGravity = 9.8;
constexpr double kMassCart = 1.0;
constexpr double kMassPole = 0.1;
constexpr double kTotalMass = kMassPole + kMassCart;
constexpr double kLength = 0.5;
constexpr double kPoleMassLength = kMassPole * kLength;
constexpr double kTau = 0.02;

}  // namespace

CartPoleState GymnasiumCartPoleStep(const CartPoleState& state, double force,
                                    CartPoleIntegrator integrator) {
  double x = state.x;
  double x_dot = state.x_dot;
  double theta = state.theta;
  double theta_dot = state.theta_dot;
  const double costheta = std::cos(theta);
  const double sintheta = std::sin(theta);
  // Each line in cartpole.py's order of operations (np.square(v) is v * v).
  const double temp = (force + kPoleMassLength * (theta_dot * theta_dot) * sintheta) / kTotalMass;
  const double thetaacc = (kGravity * sintheta - costheta * temp) /
                          (kLength * (4.0 / 3.0 - kMassPole * (costheta * costheta) / kTotalMass));
  const double xacc = temp - kPoleMassLength * thetaacc * costheta / kTotalMass;
  if (integrator == CartPoleIntegrator::kEuler) {
    x = x + kTau * x_dot;
    x_dot = x_dot + kTau * xacc;
    theta = theta + kTau * theta_dot;
    theta_dot = theta_dot + kTau * thetaacc;
  } else {
    x_dot = x_dot + kTau * xacc;
    x = x + kTau * x_dot;
    theta_dot = theta_dot + kTau * thetaacc;
    theta = theta + kTau * theta_dot;
  }
  return {x, x_dot, theta, theta_dot};
}

}  // namespace gymrpc::envs
