# The daemon: a library with the service (also used by the tests), and the executable.
add_library(gymrpc_server_lib
  authenticator.cc
  call_tracker.cc
  env_handlers.cc
  env_server.cc
  health_service.cc
  listen_address.cc
  lease_call.cc
  lease_table.cc
  metrics.cc
  metrics_endpoint.cc
  metrics_process.cc
  request_bytes.cc
  session_call.cc
  session_store.cc
)
target_link_libraries(gymrpc_server_lib PUBLIC gymrpc_physics gymrpc_wire gymrpc_proto
                                               grpc_service_protos glog::glog
                                               prometheus-cpp::core prometheus-cpp::pull)
gymrpc_set_warnings(gymrpc_server_lib)

add_executable(gymrpc-server main.cc)
target_link_libraries(gymrpc-server PRIVATE gymrpc_server_lib gflags gRPC::grpc++_reflection)
gymrpc_set_warnings(gymrpc-server)

