# Pure C++ environments: no gRPC or protobuf in here.
add_library(gymrpc_envs
  env.cc
  kwargs.cc
  order_enforcing.cc
  registry.cc
  render/ansi.cc
  render/canvas.cc
  time_limit.cc
  toy_text/categorical_sample.cc
  toy_text/grid_world.cc
  toy_text/grid_world_config.cc
  toy_text/register_toy_text.cc
  toy_text/taxi.cc
  toy_text/taxi_render.cc
  vector_env.cc
)
target_link_libraries(gymrpc_envs PUBLIC gymrpc_common)
gymrpc_set_warnings(gymrpc_envs)

add_subdirectory(physics)
