#include "envs/physics/pendulum_cart_model.h"

#include <cmath>
#include <memory>

namespace gymrpc::envs {
namespace {

constexpr int kCartLink = 0;
constexpr int kRodLink = 1;
constexpr int kTipLink = 2;

}  // namespace

PendulumCartModel::PendulumCartModel(const PendulumCartParams& params)
    : params_(params), world_(params.gravity, params.internal_time_step) {
  const double length = params.pole_length;
  auto body = std::make_unique<btMultiBody>(3, /*mass=*/0.0, btVector3(0, 0, 0),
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
  // A thin uniform rod: m L^2 / 12 about its centre across the rod, nothing along it.
  const double rod_inertia = params.rod_mass * length * length / 12;
  body->setupRevolute(kRodLink, params.rod_mass, btVector3(rod_inertia, rod_inertia, 0), kCartLink,
                      identity, btVector3(0, 1, 0), zero, btVector3(0, 0, length / 2),
                      /*disableParentCollision=*/true);
  // A point mass at the rod's end: no inertia about its own centre.
  body->setupFixed(kTipLink, params.tip_mass, zero, kRodLink, identity, btVector3(0, 0, length / 2),
                   zero);
  body->finalizeMultiDof();
  body_ = world_.AddMultiBody(std::move(body));
}

void PendulumCartModel::SetState(const PendulumCartState& state) {
  body_->clearForcesAndTorques();
  body_->setJointPos(kCartLink, state.x);
  body_->setJointVel(kCartLink, state.x_dot);
  body_->setJointPos(kRodLink, state.theta);
  body_->setJointVel(kRodLink, state.theta_dot);
}

PendulumCartState PendulumCartModel::State() const {
  return {body_->getJointPos(kCartLink), body_->getJointVel(kCartLink),
          body_->getJointPos(kRodLink), body_->getJointVel(kRodLink)};
}

void PendulumCartModel::Step(double duration, double cart_force, double tip_force) {
  const double dt = params_.internal_time_step;
  const int steps = static_cast<int>(std::lround(duration / dt));
  // Bullet clears applied forces after every step, so they are applied before each one.
  for (int i = 0; i < steps; ++i) {
    body_->addJointTorque(kCartLink, cart_force);
    if (tip_force != 0.0) body_->addLinkForce(kTipLink, btVector3(tip_force, 0, 0));
    world_.Step(dt);
  }
}

}  // namespace gymrpc::envs
