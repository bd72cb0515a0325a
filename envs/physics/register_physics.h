// Registers the Bullet physics environments: CartPole-v1, Pendulum-v1, PendulumCart-v0,
// Elevator-v0 and ElevatorDiscrete-v0.
#ifndef GYMRPC_ENVS_PHYSICS_REGISTER_PHYSICS_H_
#define GYMRPC_ENVS_PHYSICS_REGISTER_PHYSICS_H_

#include "absl/status/status.h"
#include "envs/registry.h"

namespace gymrpc::envs {

absl::Status RegisterPhysicsEnvs(Registry& registry);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_REGISTER_PHYSICS_H_
