# gymrpc_proto: C++ code generated from proto/gymrpc/v1 at build time.
set(GYMRPC_PROTO_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/gymrpc/v1/env_service.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/gymrpc/v1/spaces.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/gymrpc/v1/tensor.proto
)
# The Python client generates its stubs from the same files.
set(GYMRPC_PROTO_FILES ${GYMRPC_PROTO_FILES} PARENT_SCOPE)

add_library(gymrpc_proto ${GYMRPC_PROTO_FILES})
target_link_libraries(gymrpc_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(gymrpc_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

protobuf_generate(TARGET gymrpc_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET gymrpc_proto LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
