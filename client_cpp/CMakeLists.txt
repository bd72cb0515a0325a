# The C++ client library: RemoteEnv and the agent-facing Env interface.
add_library(gymrpc_client remote_env.cc)
target_link_libraries(gymrpc_client PUBLIC gymrpc_common gymrpc_wire gymrpc_proto gRPC::grpc++)
gymrpc_set_warnings(gymrpc_client)
