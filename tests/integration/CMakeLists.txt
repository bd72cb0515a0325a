# Integration tests: the real gymrpc-server process on a loopback port, driven by the client.
add_library(gymrpc_server_process server_process.cc child_process.cc)
target_link_libraries(gymrpc_server_process PUBLIC absl::statusor absl::strings)
target_include_directories(gymrpc_server_process PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(gymrpc_server_process
                           PRIVATE GYMRPC_SERVER_PATH="$<TARGET_FILE:gymrpc-server>")
add_dependencies(gymrpc_server_process gymrpc-server)
gymrpc_set_warnings(gymrpc_server_process)

gymrpc_add_test(NAME remote_env_test SOURCES remote_env_test.cc
                LIBS gymrpc_client gymrpc_physics gymrpc_server_process)
gymrpc_add_test(NAME auth_test SOURCES auth_test.cc
                LIBS gymrpc_client gymrpc_server_process grpc_service_protos)
gymrpc_add_test(NAME server_limits_test SOURCES server_limits_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME client_faults_test SOURCES client_faults_test.cc
                LIBS gymrpc_client gymrpc_server_process)
target_compile_definitions(client_faults_test
                           PRIVATE GYMRPC_TRAIN_PATH="$<TARGET_FILE:gymrpc-train>")
add_dependencies(client_faults_test gymrpc-train)
gymrpc_add_test(NAME reconnect_test SOURCES reconnect_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME training_faults_test SOURCES training_faults_test.cc
                LIBS gymrpc_train gymrpc_server_process)
target_compile_definitions(training_faults_test
                           PRIVATE GYMRPC_TRAIN_PATH="$<TARGET_FILE:gymrpc-train>")
add_dependencies(training_faults_test gymrpc-train)
gymrpc_add_test(NAME episode_tool_test SOURCES episode_tool_test.cc LIBS gymrpc_server_process)
target_compile_definitions(episode_tool_test
                           PRIVATE GYMRPC_TRAIN_PATH="$<TARGET_FILE:gymrpc-train>"
                                   GYMRPC_EPISODE_PATH="$<TARGET_FILE:gymrpc-episode>")
add_dependencies(episode_tool_test gymrpc-train gymrpc-episode)
gymrpc_add_test(NAME train_tool_test SOURCES train_tool_test.cc LIBS gymrpc_server_process)
target_compile_definitions(train_tool_test PRIVATE GYMRPC_TRAIN_PATH="$<TARGET_FILE:gymrpc-train>")
add_dependencies(train_tool_test gymrpc-train)
gymrpc_add_test(NAME server_memory_test SOURCES server_memory_test.cc
                LIBS gymrpc_client gymrpc_server_process gymrpc_bench_support)
gymrpc_add_test(NAME error_matrix_test SOURCES error_matrix_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME tls_test SOURCES tls_test.cc LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME concurrent_clients_test SOURCES concurrent_clients_test.cc
                LIBS gymrpc_client gymrpc_physics gymrpc_server_process)
gymrpc_add_test(NAME remote_vector_env_test SOURCES remote_vector_env_test.cc
                LIBS gymrpc_client gymrpc_physics gymrpc_server_process)
gymrpc_add_test(NAME session_stream_test SOURCES session_stream_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME lease_test SOURCES lease_test.cc LIBS gymrpc_proto gymrpc_server_process)
gymrpc_add_test(NAME server_errors_test SOURCES server_errors_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME server_lifecycle_test SOURCES server_lifecycle_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME server_fairness_test SOURCES server_fairness_test.cc
                LIBS gymrpc_client gymrpc_server_process)
gymrpc_add_test(NAME unix_socket_test SOURCES unix_socket_test.cc
                LIBS gymrpc_client gymrpc_server_process)
target_compile_definitions(unix_socket_test
                           PRIVATE GYMRPC_TRAIN_PATH="$<TARGET_FILE:gymrpc-train>"
                                   GYMRPC_SERVER_PATH="$<TARGET_FILE:gymrpc-server>")
add_dependencies(unix_socket_test gymrpc-train)

target_link_libraries(server_lifecycle_test PRIVATE grpc_service_protos)
gymrpc_add_test(NAME multi_server_vector_env_test SOURCES multi_server_vector_env_test.cc
                LIBS gymrpc_client gymrpc_server_process)
target_compile_definitions(multi_server_vector_env_test
                           PRIVATE GYMRPC_TRAIN_PATH="$<TARGET_FILE:gymrpc-train>")
add_dependencies(multi_server_vector_env_test gymrpc-train)
gymrpc_add_test(NAME sweep_test SOURCES sweep_test.cc LIBS gymrpc_sweep gymrpc_server_process)
target_compile_definitions(sweep_test PRIVATE GYMRPC_SWEEP_PATH="$<TARGET_FILE:gymrpc-sweep>")
add_dependencies(sweep_test gymrpc-sweep)

# The metrics (--metrics_address): the server's /metrics read over HTTP, and scraped by a real
# Prometheus (Debian's /usr/bin/prometheus; `ctest -L prometheus`, skipped without it).
add_library(gymrpc_metrics_testing metrics_server.cc http_get.cc prometheus_process.cc)
target_link_libraries(gymrpc_metrics_testing PUBLIC gymrpc_server_process protobuf::libprotobuf
                                                    absl::statusor absl::strings
                                                    absl::str_format)
target_compile_definitions(gymrpc_metrics_testing
                           PUBLIC GYMRPC_SERVER_PATH="$<TARGET_FILE:gymrpc-server>")
gymrpc_set_warnings(gymrpc_metrics_testing)
gymrpc_add_test(NAME metrics_endpoint_test SOURCES metrics_endpoint_test.cc
                LIBS gymrpc_client gymrpc_metrics_testing)
add_executable(prometheus_test prometheus_test.cc)
target_link_libraries(prometheus_test PRIVATE gymrpc_client gymrpc_metrics_testing GTest::gmock
                                              GTest::gtest GTest::gtest_main)
gymrpc_set_warnings(prometheus_test)
# Prometheus starts in seconds and scrapes every second; the load lasts 12 s.
gtest_discover_tests(prometheus_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS prometheus TIMEOUT 300
                                SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# The agents' learning targets, over the wire (ctest -L learning): seed 0 of each in the default
# suite, and the runs over seeds 0-4 (the tests named "...FiveSeeds", 8 to 12 minutes of test
# time) under their own label, learning_five_seeds, which scripts/test runs only when asked.
add_executable(learning_test learning_test.cc)
target_link_libraries(learning_test PRIVATE gymrpc_train gymrpc_server_process GTest::gmock
                                            GTest::gtest GTest::gtest_main)
gymrpc_set_warnings(learning_test)
# On the portable kernels (rl/nn/matrix_kernels.h), whatever the CPU, so that the fixed-seed
# figures are the same on every x86-64 machine.
gtest_discover_tests(learning_test DISCOVERY_TIMEOUT 60 TEST_FILTER "-*FiveSeeds"
                     PROPERTIES LABELS learning TIMEOUT 600 ENVIRONMENT GYMRPC_NN_KERNELS=portable)
gtest_discover_tests(learning_test DISCOVERY_TIMEOUT 60 TEST_FILTER "*FiveSeeds"
                     PROPERTIES LABELS learning_five_seeds TIMEOUT 1200
                                ENVIRONMENT GYMRPC_NN_KERNELS=portable)

# The short commands of docs/agents.md and their figures (about a minute in all).
add_executable(documented_commands_test documented_commands_test.cc)
target_link_libraries(documented_commands_test PRIVATE gymrpc_server_process GTest::gmock
                                                       GTest::gtest GTest::gtest_main)
target_compile_definitions(documented_commands_test
                           PRIVATE GYMRPC_TRAIN_PATH="$<TARGET_FILE:gymrpc-train>")
add_dependencies(documented_commands_test gymrpc-train)
gymrpc_set_warnings(documented_commands_test)
gtest_discover_tests(documented_commands_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS learning TIMEOUT 600 ENVIRONMENT GYMRPC_NN_KERNELS=portable)
