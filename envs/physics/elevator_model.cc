#include "envs/physics/elevator_model.h"

#include <utility>

#include "BulletCollision/CollisionShapes/btBoxShape.h"
#include "BulletDynamics/Featherstone/btMultiBodyGearConstraint.h"
#include "BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h"

namespace gymrpc::envs {
namespace {

constexpr int kRotor = 0;
constexpr int kSheave = 1;
constexpr int kCar = 2;
constexpr int kNumLinks = 3;

// Masses of the rotating parts (their weight acts on fixed axes, so only their inertia about
// the axis matters) and the car's size, for its inertia (irrelevant on a prismatic joint but
// Bullet needs one).
constexpr double kRotorMass = 30.0;
constexpr double kSheaveMass = 50.0;
constexpr double kCarWidth = 1.6, kCarDepth = 1.4, kCarHeight = 2.2;
// Fraction of a gear constraint's position error corrected per internal step.
constexpr double kGearErp = 0.2;
// Gauss-Seidel sweeps per internal step. The two gears hardly couple (elevator_model.h): over the
// tests' 70 s episode 5 sweeps keep the rotor within 5e-11 m (in car metres) of the car with the
// default gear ratio and 8e-9 m with the largest, 100; 3 sweeps 4e-8 m and 6e-7 m.
constexpr int kSolverIterations = 5;

btVector3 BoxInertia(double mass, double x, double y, double z) {
  return btVector3(mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12,
                   mass * (x * x + y * y) / 12);
}

// A disc-like part spinning about the x axis with `axial` inertia.
btVector3 SpinnerInertia(double axial) { return btVector3(axial, axial / 2, axial / 2); }

// A gear between two links of `body`. Keep both on one body: Bullet's gear ERP reads link B's
// position from body A.
std::unique_ptr<btMultiBodyGearConstraint> Gear(btMultiBody* body, int link_a, int link_b,
                                                double ratio) {
  auto gear = std::make_unique<btMultiBodyGearConstraint>(
      body, link_a, body, link_b, btVector3(0, 0, 0), btVector3(0, 0, 0),
      btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
  gear->setGearRatio(ratio);
  gear->setErp(kGearErp);
  gear->setRelativePositionTarget(0);  // The joints start consistent: q_A + ratio * q_B = 0.
  gear->setMaxAppliedImpulse(1e30);
  return gear;
}

}  // namespace

ElevatorModel::ElevatorModel(const ElevatorDriveTrain& drive, double height, double load)
    : drive_(drive), world_(std::make_unique<BulletWorld>(drive.gravity, kInternalTimeStep)) {
  btContactSolverInfo& solver = world_->world().getSolverInfo();
  solver.m_numIterations = kSolverIterations;
  // Bullet's multibody solver does not apply the split-impulse position correction, which takes
  // over from the ERP once a limit is passed by more than 4 cm
  // (m_splitImpulsePenetrationThreshold): with it, an empty car driven into the upper buffer at +50
  // N m came to rest 4.1 cm past it.
  solver.m_splitImpulse = false;
  auto body = std::make_unique<btMultiBody>(kNumLinks, 1.0, btVector3(1, 1, 1), /*fixedBase=*/true,
                                            /*canSleep=*/false);
  const btQuaternion identity = btQuaternion::getIdentity();
  const btVector3 zero(0, 0, 0);
  const btVector3 x_axis(1, 0, 0), z_axis(0, 0, 1);
  const double top = drive.upper_buffer + 3.0;  // The machine room, above the shaft.
  body->setupRevolute(kRotor, kRotorMass, SpinnerInertia(drive.motor_inertia), -1, identity, x_axis,
                      btVector3(0, 1.0, top), zero, true);
  body->setupRevolute(kSheave, kSheaveMass, SpinnerInertia(drive.sheave_inertia), -1, identity,
                      x_axis, btVector3(0, 0, top), zero, true);
  const double car_link_mass = drive.car_mass + load + drive.counterweight_mass;
  body->setupPrismatic(kCar, car_link_mass,
                       BoxInertia(car_link_mass, kCarWidth, kCarDepth, kCarHeight), -1, identity,
                       z_axis, btVector3(-0.8, 0, 0), zero, true);
  body->finalizeMultiDof();
  body->setJointPos(kCar, height);
  body->setJointPos(kSheave, height / drive.sheave_radius);
  body->setJointPos(kRotor, drive.gear_ratio * height / drive.sheave_radius);
  body_ = world_->AddMultiBody(std::move(body));
  load_ = load;

  for (int link = 0; link < kNumLinks; ++link) {
    world_->AddCollider(body_, link, std::make_unique<btBoxShape>(btVector3(0.1, 0.1, 0.1)),
                        /*collides=*/false);
  }
  world_->AddConstraint(Gear(body_, kRotor, kCar, -drive.gear_ratio / drive.sheave_radius));
  world_->AddConstraint(Gear(body_, kSheave, kCar, -1.0 / drive.sheave_radius));
  auto buffers = std::make_unique<btMultiBodyJointLimitConstraint>(body_, kCar, drive.lower_buffer,
                                                                   drive.upper_buffer);
  buffers->setMaxAppliedImpulse(1e30);
  world_->AddConstraint(std::move(buffers));
}

void ElevatorModel::SetLoad(double load) {
  btMultibodyLink& car = body_->getLink(kCar);
  car.m_mass = drive_.car_mass + load + drive_.counterweight_mass;
  car.m_inertiaLocal = BoxInertia(car.m_mass, kCarWidth, kCarDepth, kCarHeight);
  load_ = load;
}

void ElevatorModel::Step(double torque, double duration) {
  // The counterweight's pull, M_cw g up, plus as much again against the gravity Bullet applies
  // to its mass on the car link.
  const double counterweight_force = 2 * drive_.counterweight_mass * drive_.gravity;
  world_->Step(duration, [&] {
    body_->addJointTorque(kRotor, torque);
    body_->addJointTorque(kCar, counterweight_force);
  });
}

double ElevatorModel::car_position() const { return body_->getJointPos(kCar); }
double ElevatorModel::car_velocity() const { return body_->getJointVel(kCar); }
double ElevatorModel::rotor_angle() const { return body_->getJointPos(kRotor); }
double ElevatorModel::sheave_angle() const { return body_->getJointPos(kSheave); }

}  // namespace gymrpc::envs
