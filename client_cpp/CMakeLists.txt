# The C++ client library: RemoteEnv, the agent-facing Env interface, PNG output of frames.
add_library(gymrpc_client png.cc remote_env.cc)
target_link_libraries(gymrpc_client PUBLIC gymrpc_common gymrpc_wire gymrpc_proto gRPC::grpc++
                                    PRIVATE PkgConfig::STB)
gymrpc_set_warnings(gymrpc_client)
