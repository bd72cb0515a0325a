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
target_include_directories(gymrpc_proto PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
                                               $<INSTALL_INTERFACE:include>)

protobuf_generate(TARGET gymrpc_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET gymrpc_proto LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

# gRPC's own health service (the server implements it on its completion queues) and the
# reflection service's stubs (the tests check that the server offers it).
# (protobuf_generate mislays the outputs of protos outside the source tree, hence the command.)
set(grpc_proto_dir /usr/share/grpc-proto)
set(grpc_service_out ${CMAKE_CURRENT_BINARY_DIR}/grpc_services)
set(grpc_service_protos grpc/health/v1/health grpc/reflection/v1alpha/reflection)
set(grpc_service_sources)
foreach(name ${grpc_service_protos})
  set(outputs ${grpc_service_out}/${name}.pb.cc ${grpc_service_out}/${name}.pb.h
              ${grpc_service_out}/${name}.grpc.pb.cc ${grpc_service_out}/${name}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${grpc_service_out}
    COMMAND protobuf::protoc -I ${grpc_proto_dir} --cpp_out=${grpc_service_out}
            --grpc_out=${grpc_service_out}
            --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
            ${grpc_proto_dir}/${name}.proto
    DEPENDS ${grpc_proto_dir}/${name}.proto
    VERBATIM)
  list(APPEND grpc_service_sources ${outputs})
endforeach()
add_library(grpc_service_protos ${grpc_service_sources})
target_link_libraries(grpc_service_protos PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(grpc_service_protos PUBLIC ${grpc_service_out})
