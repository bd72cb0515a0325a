// BulletWorld: one Bullet multibody world, owned by one environment (never shared, so
// environments step in parallel on different threads), with everything Bullet needs kept alive
// in the right order. It switches off what would make Bullet's motion differ from the ideal
// equations an environment documents: damping, sleeping and the gyroscopic clamp.
#ifndef GYMRPC_ENVS_PHYSICS_BULLET_WORLD_H_
#define GYMRPC_ENVS_PHYSICS_BULLET_WORLD_H_

#include <functional>
#include <memory>
#include <vector>

#include "BulletCollision/BroadphaseCollision/btDbvtBroadphase.h"
#include "BulletCollision/CollisionDispatch/btCollisionDispatcher.h"
#include "BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h"
#include "BulletCollision/CollisionShapes/btCollisionShape.h"
#include "BulletDynamics/Featherstone/btMultiBody.h"
#include "BulletDynamics/Featherstone/btMultiBodyConstraint.h"
#include "BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h"
#include "BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h"
#include "BulletDynamics/Featherstone/btMultiBodyLinkCollider.h"

#ifndef BT_USE_DOUBLE_PRECISION
#error "gymrpc's physics needs Bullet's double-precision build (pkg-config bullet-float64)"
#endif

namespace gymrpc::envs {

class BulletWorld {
 public:
  // A world with gravity (0, 0, -gravity) and a fixed internal time step.
  BulletWorld(double gravity, double internal_time_step);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // Adds `body` (already finalized with finalizeMultiDof) with damping and sleeping off.
  btMultiBody* AddMultiBody(std::unique_ptr<btMultiBody> body);
  // Gives link `link` (-1: the base) of `body` a collider of `shape`. Bullet ignores multibody
  // constraints between links without colliders; `collides` false keeps the collider out of
  // contact generation.
  void AddCollider(btMultiBody* body, int link, std::unique_ptr<btCollisionShape> shape,
                   bool collides = false);
  btMultiBodyConstraint* AddConstraint(std::unique_ptr<btMultiBodyConstraint> constraint);

  // Advances by `duration`, rounded to a whole number of internal steps. Bullet clears applied
  // forces and torques after every internal step, so a force meant for the whole duration must
  // be applied by `apply_forces`, which runs before each internal step.
  void Step(double duration, const std::function<void()>& apply_forces = nullptr);

  double internal_time_step() const { return internal_time_step_; }
  btMultiBodyDynamicsWorld& world() { return *world_; }

 private:
  double internal_time_step_;
  btDefaultCollisionConfiguration collision_configuration_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btMultiBodyConstraintSolver solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;
  std::vector<std::unique_ptr<btMultiBody>> bodies_;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_BULLET_WORLD_H_
