# Benchmarks. Not tests: nothing here asserts a time (the one test below checks the output's
# shape). scripts/bench runs them all; bench/README.md explains each.
find_package(benchmark CONFIG REQUIRED)

add_executable(env_step_bench env_step_bench.cc)
target_link_libraries(env_step_bench PRIVATE gymrpc_physics benchmark::benchmark)
gymrpc_set_warnings(env_step_bench)

add_executable(nn_bench nn_bench.cc)
target_link_libraries(nn_bench PRIVATE gymrpc_nn benchmark::benchmark)
gymrpc_set_warnings(nn_bench)

# Figures measured against a baseline taken in the same run: percentiles, interleaving, the raw
# TCP ping-pong, and the JSON every figure is printed as.
add_library(gymrpc_bench_support figure.cc interleave.cc percentiles.cc tcp_ping_pong.cc)
target_include_directories(gymrpc_bench_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gymrpc_bench_support PUBLIC absl::status absl::statusor absl::strings
                                                  absl::str_format Threads::Threads)
gymrpc_set_warnings(gymrpc_bench_support)

# wire_latency_bench starts the real server through the integration tests' ServerProcess
# (tests/integration), which exists only when the tests are built.
if(NOT GYMRPC_BUILD_TESTS)
  message(STATUS "GYMRPC_BUILD_TESTS is off: wire_latency_bench is not built")
  return()
endif()
add_executable(wire_latency_bench wire_latency_bench.cc wire_figures.cc)
target_link_libraries(wire_latency_bench PRIVATE gymrpc_bench_support gymrpc_client
                                                 gymrpc_server_process gflags)
gymrpc_set_warnings(wire_latency_bench)

# A smoke test, in the normal suite (label `bench`; `ctest -LE bench` leaves it out): a tiny
# run must print one valid JSON object per figure with every key. The top level enables
# testing only after this directory, hence enable_testing() here.
if(GYMRPC_SYSTEM_PYTHON)
  enable_testing()
  add_test(NAME bench.wire_latency_smoke
           COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.py
                   $<TARGET_FILE:wire_latency_bench> --samples=200 --warmup=20 --block=50)
  set_tests_properties(bench.wire_latency_smoke PROPERTIES LABELS bench TIMEOUT 60)
endif()
