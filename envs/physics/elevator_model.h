// ElevatorModel: the electromechanical drive train of Elevator-v0 in Bullet. A motor rotor turns
// a gearbox and a traction sheave; the rope over the sheave carries the car on one side and the
// counterweight on the other.
//
// One fixed-base btMultiBody with three one-degree-of-freedom links, all children of the base:
//   link 0 rotor   revolute, inertia motor_inertia about its axis, driven by the torque
//   link 1 sheave  revolute, inertia sheave_inertia
//   link 2 car     prismatic along +z; its joint position is the height of the car floor (m)
// The rope makes the counterweight move exactly opposite to the car, so it is part of the car
// link: mass car_mass + load + counterweight_mass, with a constant upward force of
// 2 counterweight_mass g on the car's joint (Bullet's gravity pulls the counterweight's mass down
// with the car, where the real counterweight pulls the car up through the rope). The motion is
// the same as with a counterweight link geared to the car; the gear is one Gauss-Seidel row less.
// Two btMultiBodyGearConstraints, which Bullet writes as qdot_A + ratio * qdot_B = 0, gear each
// rotating part to the car:
//   rotor  + (-gear_ratio / sheave_radius) * car = 0   motor speed = (N / r) * car speed
//   sheave + (-1 / sheave_radius)          * car = 0   rope speed = sheave_radius * sheave speed
// Both rows share the heavy car, so they hardly couple: A_12 / sqrt(A_11 A_22), with A = J M^-1 J^T
// the rows' effective inverse mass, is 0.04 with the defaults, and Gauss-Seidel's error shrinks by
// its square, 1.4e-3, per sweep. A chain rotor-sheave-car shares the light sheave instead, a
// coupling of 0.87: with 50 sweeps per internal step it still left the rotor 5e-6 m (in car
// metres) off the car, where 5 sweeps of the two rows leave it 5e-11 m off.
// Gear constraints are velocity-level; each also gets an ERP on its position error (Bullet's
// m_erp/m_relativePositionTarget) so that the coupled joint positions do not drift apart. Bullet
// drops a multibody constraint whose body has no collider, so every link has a non-colliding
// one. A btMultiBodyJointLimitConstraint on the car joint is the pair of buffers that stop the
// car at lower_buffer and upper_buffer.
//
// Eliminating the constraints gives the reduced one-degree-of-freedom equation (tests compare
// Bullet against it):
//   (M_car + M_load + M_cw + J_motor (N/r)^2 + J_sheave / r^2) x'' = T N / r - (M_car + M_load -
//   M_cw) g
// with N = gear_ratio and r = sheave_radius.
#ifndef GYMRPC_ENVS_PHYSICS_ELEVATOR_MODEL_H_
#define GYMRPC_ENVS_PHYSICS_ELEVATOR_MODEL_H_

#include <memory>

#include "envs/physics/bullet_world.h"

namespace gymrpc::envs {

struct ElevatorDriveTrain {
  double motor_inertia = 0.01;        // kg m^2, rotor of a ~10 kW machine.
  double gear_ratio = 20.0;           // motor turns per sheave turn.
  double sheave_radius = 0.2;         // m.
  double sheave_inertia = 1.0;        // kg m^2, a 50 kg disc of radius 0.2 m (m r^2 / 2).
  double car_mass = 500.0;            // kg, the empty car.
  double counterweight_mass = 800.0;  // kg.
  double gravity = 9.81;              // m/s^2.
  double lower_buffer = -1.0;         // m, lowest height of the car floor.
  double upper_buffer = 13.0;         // m, highest height of the car floor.
};

class ElevatorModel {
 public:
  // Bullet's fixed internal step: 5 ms, 20 per 0.1 s control period. Bullet's semi-implicit
  // Euler then leads the exact motion by 0.5 * dt * (v - v0): 2.5 mm at the setpoint's 1 m/s,
  // which moves the PID baseline's return (elevator.h) to -15.78 from -15.93 at 1 ms; 1 ms cost
  // five times as much.
  static constexpr double kInternalTimeStep = 5e-3;

  // The car at rest with its floor at `height` and `load` kg aboard.
  ElevatorModel(const ElevatorDriveTrain& drive, double height, double load);

  // Sets the car link's mass to car_mass + load + counterweight_mass (and its inertia in
  // proportion).
  void SetLoad(double load);
  // Advances by `duration` (a whole number of internal steps) with the motor torque `torque`
  // (N m) held, re-applied before every internal step (Bullet clears it after each).
  void Step(double torque, double duration);

  double car_position() const;  // Height of the car floor, m.
  double car_velocity() const;  // m/s, up positive.
  double rotor_angle() const;   // rad.
  double sheave_angle() const;  // rad.
  double load() const { return load_; }
  const ElevatorDriveTrain& drive() const { return drive_; }

 private:
  ElevatorDriveTrain drive_;
  double load_ = 0.0;
  std::unique_ptr<BulletWorld> world_;
  btMultiBody* body_ = nullptr;
};

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_ELEVATOR_MODEL_H_
