#include "envs/physics/bullet_world.h"

#include <cmath>

namespace gymrpc::envs {
namespace {

// Bullet's default collision configuration preallocates pools of 4,096 contact manifolds and
// 4,096 collision algorithms, about 7 MB per world, although our worlds hold a few bodies with
// at most a handful of contacts: a server full of CartPoles would need gigabytes. Small pools
// suffice, and Bullet falls back to the heap if one ever runs out.
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 16;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 16;
  return info;
}

}  // namespace

BulletWorld::BulletWorld(double gravity, double internal_time_step)
    : internal_time_step_(internal_time_step),
      collision_configuration_(SmallPools()),
      dispatcher_(&collision_configuration_) {
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher_, &broadphase_, &solver_,
                                                      &collision_configuration_);
  world_->setGravity(btVector3(0, 0, -gravity));
}

BulletWorld::~BulletWorld() {
  // The world refers to everything else: take it all out before any of it is destroyed.
  for (auto& constraint : constraints_) world_->removeMultiBodyConstraint(constraint.get());
  for (auto& collider : colliders_) world_->removeCollisionObject(collider.get());
  for (auto& body : bodies_) world_->removeMultiBody(body.get());
  world_.reset();
}

btMultiBody* BulletWorld::AddMultiBody(std::unique_ptr<btMultiBody> body) {
  body->setLinearDamping(0);
  body->setAngularDamping(0);
  body->setCanSleep(false);
  body->setCanWakeup(true);
  // The clamp limits angular speed to keep games stable; ideal equations have no such limit.
  body->setMaxCoordinateVelocity(1e30);
  body->setMaxAppliedImpulse(1e30);
  world_->addMultiBody(body.get());
  bodies_.push_back(std::move(body));
  return bodies_.back().get();
}

void BulletWorld::AddCollider(btMultiBody* body, int link, std::unique_ptr<btCollisionShape> shape,
                              bool collides) {
  auto collider = std::make_unique<btMultiBodyLinkCollider>(body, link);
  collider->setCollisionShape(shape.get());
  // A collider that collides with nothing: group 0, mask 0.
  const int group = collides ? btBroadphaseProxy::DefaultFilter : 0;
  const int mask = collides ? btBroadphaseProxy::AllFilter : 0;
  world_->addCollisionObject(collider.get(), group, mask);
  if (link < 0) {
    body->setBaseCollider(collider.get());
  } else {
    body->getLink(link).m_collider = collider.get();
  }
  shapes_.push_back(std::move(shape));
  colliders_.push_back(std::move(collider));
}

btMultiBodyConstraint* BulletWorld::AddConstraint(
    std::unique_ptr<btMultiBodyConstraint> constraint) {
  world_->addMultiBodyConstraint(constraint.get());
  constraints_.push_back(std::move(constraint));
  return constraints_.back().get();
}

void BulletWorld::Step(double duration, const std::function<void()>& apply_forces) {
  const int steps = static_cast<int>(std::lround(duration / internal_time_step_));
  for (int i = 0; i < steps; ++i) {
    if (apply_forces) apply_forces();
    world_->stepSimulation(internal_time_step_, 0, internal_time_step_);
  }
}

}  // namespace gymrpc::envs
