// The rgb_array frame of Elevator-v0: a 600x400 side view of the shaft, drawn with Canvas.
// Heights are to scale (the car is 2.2 m tall); the sheave and motor are drawn larger than life
// so that they show.
#ifndef GYMRPC_ENVS_PHYSICS_ELEVATOR_RENDER_H_
#define GYMRPC_ENVS_PHYSICS_ELEVATOR_RENDER_H_

#include <vector>

#include "common/tensor.h"
#include "envs/render/canvas.h"

namespace gymrpc::envs {

struct ElevatorScene {
  std::vector<double> floor_heights;  // m, the floors of the sequence (repeats allowed).
  double floor_height = 3.0;          // m between floors, for the lines in between.
  double lower_buffer = -1.0;         // m, the car's lowest and highest positions.
  double upper_buffer = 13.0;
  double car_position = 0.0;   // m, height of the car floor.
  double sheave_angle = 0.0;   // rad.
  double setpoint = 0.0;       // m.
  double torque = 0.0;         // N m, the last applied.
  double load_fraction = 0.0;  // Load / rated load, 0 to 1.
};

inline constexpr int kElevatorFrameWidth = 600;
inline constexpr int kElevatorFrameHeight = 400;
inline constexpr Color kElevatorCarColor{50, 100, 200};
inline constexpr Color kElevatorSetpointColor{220, 0, 0};

// A (400, 600, 3) uint8 frame: floor lines across the shaft with one tick per floor above the
// lowest to their right, the car (blue, a darker band for its load), the counterweight, the
// ropes over the sheave (a spoke shows its angle), the motor with a green bar for the torque
// (up for positive, 0.8 m at 50 N m) and a red triangle at the setpoint on the left wall.
Tensor RenderElevator(const ElevatorScene& scene);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_ELEVATOR_RENDER_H_
