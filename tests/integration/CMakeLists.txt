# Integration tests: the real gymrpc-server process on a loopback port, driven by the client.
add_library(gymrpc_server_process server_process.cc)
target_link_libraries(gymrpc_server_process PUBLIC absl::statusor absl::strings)
target_include_directories(gymrpc_server_process PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(gymrpc_server_process
                           PRIVATE GYMRPC_SERVER_PATH="$<TARGET_FILE:gymrpc-server>")
add_dependencies(gymrpc_server_process gymrpc-server)
gymrpc_set_warnings(gymrpc_server_process)

gymrpc_add_test(NAME remote_env_test SOURCES remote_env_test.cc
                LIBS gymrpc_client gymrpc_physics gymrpc_server_process)
gymrpc_add_test(NAME remote_vector_env_test SOURCES remote_vector_env_test.cc
                LIBS gymrpc_client gymrpc_physics gymrpc_server_process)
gymrpc_add_test(NAME session_stream_test SOURCES session_stream_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME server_errors_test SOURCES server_errors_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME server_lifecycle_test SOURCES server_lifecycle_test.cc
                LIBS gymrpc_client gymrpc_server_process)

# Stubs of gRPC's own health and reflection services, to check that the server offers them.
# (protobuf_generate mislays the outputs of protos outside the source tree, hence the command.)
set(grpc_proto_dir /usr/share/grpc-proto)
set(grpc_service_protos grpc/health/v1/health grpc/reflection/v1alpha/reflection)
set(grpc_service_sources)
foreach(name ${grpc_service_protos})
  set(outputs ${CMAKE_CURRENT_BINARY_DIR}/${name}.pb.cc ${CMAKE_CURRENT_BINARY_DIR}/${name}.pb.h
              ${CMAKE_CURRENT_BINARY_DIR}/${name}.grpc.pb.cc
              ${CMAKE_CURRENT_BINARY_DIR}/${name}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc -I ${grpc_proto_dir} --cpp_out=${CMAKE_CURRENT_BINARY_DIR}
            --grpc_out=${CMAKE_CURRENT_BINARY_DIR}
            --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
            ${grpc_proto_dir}/${name}.proto
    DEPENDS ${grpc_proto_dir}/${name}.proto
    VERBATIM)
  list(APPEND grpc_service_sources ${outputs})
endforeach()
add_library(grpc_service_protos ${grpc_service_sources})
target_link_libraries(grpc_service_protos PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(grpc_service_protos PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(server_lifecycle_test PRIVATE grpc_service_protos)

# The agents' learning targets, over the wire (ctest -L learning).
add_executable(learning_test learning_test.cc)
target_link_libraries(learning_test PRIVATE gymrpc_train gymrpc_server_process GTest::gmock
                                            GTest::gtest GTest::gtest_main)
gymrpc_set_warnings(learning_test)
gtest_discover_tests(learning_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS learning TIMEOUT 600)
