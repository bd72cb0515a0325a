# Conversion between the core types and the gymrpc.v1 messages, shared by server and client.
add_library(gymrpc_wire convert.cc packed_infos.cc parse_message.cc results_convert.cc
                        spec_convert.cc)
target_link_libraries(gymrpc_wire PUBLIC gymrpc_common gymrpc_proto)
gymrpc_set_warnings(gymrpc_wire)
