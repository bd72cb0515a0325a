// Gymnasium's CartPole update (gymnasium/envs/classic_control/cartpole.py, CartPoleEnv.step),
// for CartPole-v1's physics="gymnasium": the same equations evaluated in the same order, in
// float64, so that a trajectory equals Gymnasium's bit for bit for whole episodes. Bullet's
// multibody solves the same equations of motion but rounds differently, and a balancing policy
// amplifies a last-bit difference into a different episode within a few hundred steps.
//
// The only arithmetic not written here is cos and sin, which are the C library's: numpy's
// float64 cos and sin are the same functions except on CPUs where numpy dispatches to its
// AVX-512 (SVML) kernels, which differ from them by up to 3 ulp (there Gymnasium's own
// trajectories differ from those of a machine without AVX-512). This file is compiled with
// -ffp-contract=off, so that no multiply and add is fused into an FMA, which numpy never does.
#ifndef GYMRPC_ENVS_PHYSICS_CART_POLE_EQUATIONS_H_
#define GYMRPC_ENVS_PHYSICS_CART_POLE_EQUATIONS_H_

#include "envs/physics/cart_pole.h"

namespace gymrpc::envs {

// One step of tau = 0.02 s with `force` (N) on the cart, by `integrator`: Gymnasium's
// self.state after step().
CartPoleState GymnasiumCartPoleStep(const CartPoleState& state, double force,
                                    CartPoleIntegrator integrator);

}  // namespace gymrpc::envs

#endif  // GYMRPC_ENVS_PHYSICS_CART_POLE_EQUATIONS_H_
