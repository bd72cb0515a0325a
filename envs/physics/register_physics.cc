#include "envs/physics/register_physics.h"

#include "common/status_macros.h"
#include "envs/physics/cart_pole.h"
#include "envs/physics/elevator.h"
#include "envs/physics/pendulum.h"
#include "envs/physics/pendulum_cart.h"

namespace gymrpc::envs {

absl::Status RegisterPhysicsEnvs(Registry& registry) {
  RETURN_IF_ERROR(registry.Register(CartPoleSpec(), MakeCartPole));
  RETURN_IF_ERROR(registry.Register(PendulumSpec(), MakePendulum));
  RETURN_IF_ERROR(registry.Register(PendulumCartSpec(), MakePendulumCart));
  RETURN_IF_ERROR(registry.Register(ElevatorSpec(), MakeElevator));
  RETURN_IF_ERROR(registry.Register(ElevatorDiscreteSpec(), MakeElevatorDiscrete));
  return absl::OkStatus();
}

}  // namespace gymrpc::envs
