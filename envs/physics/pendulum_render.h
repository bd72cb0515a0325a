// The rgb_array frame of Pendulum-v1: Gymnasium's 500x500 picture, drawn with Canvas.
#ifndef GYMRPC_ENVS_PHYSICS_PENDULUM_RENDER_H_
#define GYMRPC_ENVS_PHYSICS_PENDULUM_RENDER_H_

#include <optional>

#include "common/tensor.h"

namespace gymrpc::envs {

// A (500, 500, 3) uint8 frame as Gymnasium draws it: white background, the 1 m rod in red with
// round ends at angle `theta` (rad from upright, counter-clockwise), a black axle, 2.2 m from the
// centre to each edge. Where Gymnasium draws an image of the last torque, an arc arrow round the
// pivot, counter-clockwise for a positive `last_torque` and of radius proportional to its size;
// none without a torque (nullopt, or 0).
Tensor RenderPendulum(double theta, std::optional<double> last_torque);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_PENDULUM_RENDER_H_
