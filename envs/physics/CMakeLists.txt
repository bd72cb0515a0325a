# The Bullet physics environments, on Bullet's double-precision build (BT_USE_DOUBLE_PRECISION
# comes with the pkg-config flags, so it always matches the library).
add_library(gymrpc_physics
  bullet_world.cc
  cart_pole.cc
  cart_pole_equations.cc
  cart_pole_render.cc
  cart_target.cc
  elevator.cc
  elevator_config.cc
  elevator_model.cc
  elevator_render.cc
  floor_schedule.cc
  pendulum.cc
  pendulum_render.cc
  pendulum_cart.cc
  pendulum_cart_config.cc
  pendulum_cart_model.cc
  pendulum_cart_pid.cc
  pid_controller.cc
  register_physics.cc
)
target_link_libraries(gymrpc_physics PUBLIC gymrpc_envs PkgConfig::BULLET)
gymrpc_set_warnings(gymrpc_physics)
# Gymnasium's CartPole arithmetic, operation for operation: no multiply and add may be fused into
# an FMA (a -march with FMA, such as x86-64-v3, would otherwise allow it; numpy never fuses).
set_source_files_properties(cart_pole_equations.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
