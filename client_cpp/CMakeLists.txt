# The C++ client library: RemoteEnv and RemoteVectorEnv (and their reconnection), vector
# environments spread over several servers, the agent-facing Env interface, PNG output of frames.
add_library(gymrpc_client backoff.cc channel.cc multi_server_vector_env.cc png.cc reconnect.cc
                          remote_env.cc remote_vector_env.cc session_stream.cc unary_call.cc)
target_link_libraries(gymrpc_client PUBLIC gymrpc_common gymrpc_wire gymrpc_proto gRPC::grpc++
                                    PRIVATE PkgConfig::STB)
gymrpc_set_warnings(gymrpc_client)
add_library(gymrpc::client ALIAS gymrpc_client)

# The health probe for containers and service managers: a client of the server's gRPC health
# service.
add_executable(gymrpc-health-check health_check_main.cc)
target_link_libraries(gymrpc-health-check PRIVATE gymrpc_client grpc_service_protos gflags)
gymrpc_set_warnings(gymrpc-health-check)
