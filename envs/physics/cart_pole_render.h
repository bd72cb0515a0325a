// The rgb_array frame of CartPole-v1: Gymnasium's 600x400 picture, drawn with Canvas.
#ifndef GYMRPC_ENVS_PHYSICS_CART_POLE_RENDER_H_
#define GYMRPC_ENVS_PHYSICS_CART_POLE_RENDER_H_

#include "common/tensor.h"
#include "envs/physics/cart_pole.h"

namespace gymrpc::envs {

// A (400, 600, 3) uint8 frame as Gymnasium draws it: white background, the track as a black line
// 100 pixels above the bottom edge, a black 50x30 cart, a brown pole 10 pixels wide and a
// blue-grey axle, at 125 pixels per metre with x = 0 in the middle.
Tensor RenderCartPole(const CartPoleState& state);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_CART_POLE_RENDER_H_
