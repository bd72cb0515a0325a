# The C++ client library: RemoteEnv and RemoteVectorEnv (their unary or streaming transports,
# and their reconnection), vector environments spread over several servers, the agent-facing Env
# interface, PNG output of frames.
add_library(gymrpc_client backoff.cc channel.cc env_transport.cc multi_server_vector_env.cc png.cc
                          reconnect.cc remote_env.cc remote_vector_env.cc session_stream.cc
                          streaming_transport.cc unary_call.cc unary_transport.cc)
target_link_libraries(gymrpc_client PUBLIC gymrpc_common gymrpc_wire gymrpc_proto gRPC::grpc++
                                    PRIVATE PkgConfig::STB)
gymrpc_set_warnings(gymrpc_client)
add_library(gymrpc::client ALIAS gymrpc_client)

# The health probe for containers and service managers: a client of the server's gRPC health
# service.
add_executable(gymrpc-health-check health_check_main.cc)
target_link_libraries(gymrpc-health-check PRIVATE gymrpc_client grpc_service_protos gflags)
gymrpc_set_warnings(gymrpc-health-check)
