#include "envs/physics/pendulum_cart_model.h"

#include <cmath>
#include <memory>

namespace gymrpc::envs {
namespace {

constexpr int kCartLink = 0;
constexpr int kPoleLink = 1;

// The pole's centre of mass: its distance from the hinge, m.
double PoleCentreOfMass(const PendulumCartParams& params) {
  const double length = params.pole_length;
  return (params.rod_mass * length / 2 + params.tip_mass * length) /
         (params.rod_mass + params.tip_mass);
}

}  // namespace

PendulumCartModel::PendulumCartModel(const PendulumCartParams& params)
    : params_(params), world_(params.gravity, params.internal_time_step) {
  const double length = params.pole_length;
  auto body = std::make_unique<btMultiBody>(2, /*mass=*/0.0, btVector3(0, 0, 0),
                                            /*fixedBase=*/true, /*canSleep=*/false);
  const btQuaternion identity(0, 0, 0, 1);
  const btVector3 zero(0, 0, 0);
  // The cart only translates, so its rotational inertia never enters the motion; a 0.4 x 0.2 x
  // 0.2 m box keeps Bullet's matrices well formed.
  const double m = params.cart_mass;
  const btVector3 cart_inertia(m * (0.04 + 0.04) / 12, m * (0.16 + 0.04) / 12,
                               m * (0.16 + 0.04) / 12);
  body->setupPrismatic(kCartLink, m, cart_inertia, /*parent=*/-1, identity, btVector3(1, 0, 0),
                       zero, zero, /*disableParentCollision=*/true);
  // The pole about its centre of mass, at `com` from the hinge: a thin uniform rod (m L^2 / 12
  // about its own centre, across it, nothing along it) and a point mass at its end, each moved
  // to the common centre by the parallel-axis theorem.
  const double com = PoleCentreOfMass(params);
  const double across = params.rod_mass * length * length / 12 +
                        params.rod_mass * (length / 2 - com) * (length / 2 - com) +
                        params.tip_mass * (length - com) * (length - com);
  body->setupRevolute(kPoleLink, params.rod_mass + params.tip_mass, btVector3(across, across, 0),
                      kCartLink, identity, btVector3(0, 1, 0), zero, btVector3(0, 0, com),
                      /*disableParentCollision=*/true);
  body->finalizeMultiDof();
  body_ = world_.AddMultiBody(std::move(body));
}

void PendulumCartModel::SetState(const PendulumCartState& state) {
  body_->clearForcesAndTorques();
  body_->setJointPos(kCartLink, state.x);
  body_->setJointVel(kCartLink, state.x_dot);
  body_->setJointPos(kPoleLink, state.theta);
  body_->setJointVel(kPoleLink, state.theta_dot);
}

PendulumCartState PendulumCartModel::State() const {
  return {body_->getJointPos(kCartLink), body_->getJointVel(kCartLink),
          body_->getJointPos(kPoleLink), body_->getJointVel(kPoleLink)};
}

void PendulumCartModel::Step(double duration, double cart_force, double tip_force) {
  const double dt = params_.internal_time_step;
  const int steps = static_cast<int>(std::lround(duration / dt));
  const double tip_lever = params_.pole_length - PoleCentreOfMass(params_);
  // Bullet clears applied forces after every step, so they are applied before each one, the
  // tip force's moment with the pole's angle at the start of the step (as Bullet applies a link
  // force where the link is then).
  for (int i = 0; i < steps; ++i) {
    body_->addJointTorque(kCartLink, cart_force);
    if (tip_force != 0.0) {
      // The tip at tip_lever (sin theta, 0, cos theta) from the centre of mass, the force along
      // x: the moment about y is tip_lever cos(theta) tip_force.
      const double moment = tip_lever * std::cos(body_->getJointPos(kPoleLink)) * tip_force;
      body_->addLinkForce(kPoleLink, btVector3(tip_force, 0, 0));
      body_->addLinkTorque(kPoleLink, btVector3(0, moment, 0));
    }
    world_.Step(dt);
  }
}

}  // namespace gymrpc::envs
