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
add_library(gymrpc_bench_support figure.cc interleave.cc latency_figure.cc percentiles.cc
                                 print_figures.cc resident_memory.cc tcp_ping_pong.cc)
target_include_directories(gymrpc_bench_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gymrpc_bench_support PUBLIC absl::status absl::statusor absl::strings
                                                  absl::str_format Threads::Threads)
gymrpc_set_warnings(gymrpc_bench_support)

# The figure benches start the real server through the integration tests' ServerProcess
# (tests/integration), which exists only when the tests are built.
if(NOT GYMRPC_BUILD_TESTS)
  message(STATUS "GYMRPC_BUILD_TESTS is off: the figure benches are not built")
  return()
endif()
add_library(gymrpc_bench_server bench_server.cc)
target_link_libraries(gymrpc_bench_server PUBLIC gymrpc_server_process absl::status
                                                 absl::statusor absl::strings)
gymrpc_set_warnings(gymrpc_bench_server)

# The bare gRPC echo, gRPC's own floor under the wire figures: bench/echo.proto's code
# (generated as proto/CMakeLists.txt generates gymrpc's; included as "echo.pb.h"), and its
# server, a process of its own as gymrpc-server is, on the server's call plumbing (header-only:
# server/io_queue.h, server/unary_call.h).
add_library(gymrpc_bench_echo_proto echo.proto)
target_link_libraries(gymrpc_bench_echo_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(gymrpc_bench_echo_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET gymrpc_bench_echo_proto LANGUAGE cpp
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET gymrpc_bench_echo_proto LANGUAGE grpc
                  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
                  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR} PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

add_executable(grpc_echo_server grpc_echo_server_main.cc grpc_echo_server.cc echo_message.cc)
target_include_directories(grpc_echo_server PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(grpc_echo_server PRIVATE gymrpc_bench_echo_proto absl::statusor
                                               absl::strings Threads::Threads)
gymrpc_set_warnings(grpc_echo_server)

add_executable(wire_latency_bench wire_latency_bench.cc remote_step_probe.cc wire_figures.cc
                                  echo_figures.cc echo_message.cc echo_server_process.cc
                                  grpc_echo_client.cc grpc_echo_probe.cc metrics_figures.cc
                                  vector_step_account.cc)
target_link_libraries(wire_latency_bench PRIVATE gymrpc_bench_support gymrpc_bench_server
                                                 gymrpc_bench_echo_proto gymrpc_client
                                                 gymrpc_physics gflags)
target_compile_definitions(wire_latency_bench
                           PRIVATE GYMRPC_ECHO_SERVER_PATH="$<TARGET_FILE:grpc_echo_server>")
add_dependencies(wire_latency_bench grpc_echo_server)
gymrpc_set_warnings(wire_latency_bench)

add_executable(server_memory_bench server_memory_bench.cc memory_figures.cc)
target_link_libraries(server_memory_bench PRIVATE gymrpc_bench_support gymrpc_bench_server
                                                  gymrpc_client gflags)
gymrpc_set_warnings(server_memory_bench)

# One client's steps with and without another's expensive calls beside them.
add_executable(fairness_bench fairness_bench.cc noisy_neighbour.cc noisy_neighbour_figure.cc
                              remote_step_probe.cc)
target_link_libraries(fairness_bench PRIVATE gymrpc_bench_support gymrpc_bench_server
                                             gymrpc_client gflags)
gymrpc_set_warnings(fairness_bench)

# The in-process side trains on tests/unit/test_envs.h's adapter of envs::Env.
add_executable(training_throughput_bench training_throughput_bench.cc training_figures.cc)
target_link_libraries(training_throughput_bench PRIVATE gymrpc_bench_support
                                                        gymrpc_bench_server gymrpc_train
                                                        gymrpc_physics gflags)
gymrpc_set_warnings(training_throughput_bench)

add_executable(training_speed_bench training_speed_bench.cc anchor_runs.cc)
target_link_libraries(training_speed_bench PRIVATE gymrpc_bench_server gymrpc_train gflags)
# Its figures name the instruction set they were built for; SB3's anchor runs on Debian's Python
# (Torch and pandas are Debian packages).
if(GYMRPC_SYSTEM_PYTHON)
  set(gymrpc_anchor_python ${GYMRPC_SYSTEM_PYTHON})
else()
  set(gymrpc_anchor_python python3)
endif()
target_compile_definitions(training_speed_bench PRIVATE GYMRPC_MARCH="${GYMRPC_MARCH}"
                                                        GYMRPC_PYTHON="${gymrpc_anchor_python}")
gymrpc_set_warnings(training_speed_bench)

# Smoke tests, in the normal suite (label `bench`; `ctest -LE bench` leaves them out): a tiny
# run of each figure bench must print one valid JSON object per figure with every key, and the
# figures named. The top level enables testing only after this directory, hence
# enable_testing() here.
if(GYMRPC_SYSTEM_PYTHON)
  enable_testing()
  set(smoke ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.py)
  add_test(NAME bench.wire_latency_smoke
           COMMAND ${smoke} --expect=unary_step/CartPole-v1 --expect=streaming_step/CartPole-v1
                   --expect=streaming_vs_unary_step/CartPole-v1
                   --expect=unix_streaming_step/CartPole-v1
                   --expect=unix_streaming_step_vs_unix_round_trip/CartPole-v1
                   --expect=unix_vs_tcp_streaming_step/CartPole-v1
                   --expect=grpc_echo_unary/CartPole-v1 --expect=grpc_echo_stream/CartPole-v1
                   --expect=streaming_step_vs_grpc_echo/CartPole-v1
                   --expect=vector_step/CartPole-v1_x1 --expect=vector_step/CartPole-v1_x4
                   --expect=vector_step_part/CartPole-v1_x4/server_steps
                   --expect=vector_step_part/CartPole-v1_x4/client_conversions
                   --expect=streaming_step_metrics_on_vs_off/CartPole-v1
                   --expect=vector_step_metrics_on_vs_off/CartPole-v1_x4
                   $<TARGET_FILE:wire_latency_bench> --samples=200 --warmup=20 --block=50
                   --vector_envs=CartPole-v1 --vector_sizes=1,4 --vector_samples=100
                   --vector_warmup=10 --vector_block=25 --metrics_vector_copies=4
                   --account_sizes=4)
  add_test(NAME bench.server_memory_smoke
           COMMAND ${smoke} --expect=server_memory/Taxi-v3 --expect=server_memory/Elevator-v0
                   --expect=server_memory/make_close_leak/CartPole-v1
                   $<TARGET_FILE:server_memory_bench> --envs=20 --bullet_envs=2 --cycles=40
                   --first_cycles=10)
  add_test(NAME bench.fairness_smoke
           COMMAND ${smoke} --expect=noisy_neighbour_step/CartPole-v1
                   $<TARGET_FILE:fairness_bench> --samples=200 --warmup=20 --block=50)
  add_test(NAME bench.training_throughput_smoke
           COMMAND ${smoke} --expect=training_throughput/dqn_CartPole-v1
                   --expect=training_throughput/dqn_CartPole-v1_x4
                   $<TARGET_FILE:training_throughput_bench> --steps=300 --runs=1 --num_envs=4)
  add_test(NAME bench.training_speed_smoke
           COMMAND ${smoke} --comparisons --expect=training_speed/dqn_CartPole-v1
                   --expect=training_speed/ddpg_Pendulum-v1
                   --expect=training_speed/td3_Pendulum-v1
                   $<TARGET_FILE:training_speed_bench> --seeds=1 --dqn_num_envs=2
                   --dqn_max_steps=1500 --dqn_eval_every=500 --dqn_eval_episodes=1
                   --ddpg_steps=300)
  # The same with a stand-in anchors folder (testdata/fake_anchors: instant runs, made-up
  # figures, one SB3 seed that does not reach 475): the anchors' runs are read and ratioed.
  add_test(NAME bench.training_speed_anchors_smoke
           COMMAND ${smoke} --comparisons --measured --expect=training_speed/dqn_CartPole-v1
                   --expect=training_speed/ddpg_Pendulum-v1
                   --expect=training_speed/td3_Pendulum-v1
                   $<TARGET_FILE:training_speed_bench> --seeds=1 --dqn_num_envs=2
                   --dqn_max_steps=1500 --dqn_eval_every=500 --dqn_eval_episodes=1
                   --ddpg_steps=300 --anchors=${CMAKE_CURRENT_SOURCE_DIR}/testdata/fake_anchors
                   --rltools_seeds=2 --sb3_seeds=2)
  set_tests_properties(bench.wire_latency_smoke bench.server_memory_smoke bench.fairness_smoke
                       bench.training_throughput_smoke bench.training_speed_smoke
                       bench.training_speed_anchors_smoke
                       PROPERTIES LABELS bench TIMEOUT 60)
  # The Python client's figures (python_step_bench.py), without SB3's long comparison.
  if(TARGET gymrpc_python_stubs)
    add_test(NAME bench.python_step_smoke
             COMMAND ${smoke} --expect=python_stream_step/CartPole-v1
                     --expect=python_unary_step/CartPole-v1 ${GYMRPC_SYSTEM_PYTHON}
                     ${CMAKE_CURRENT_SOURCE_DIR}/python_step_bench.py
                     --server=$<TARGET_FILE:gymrpc-server>
                     --echo_server=$<TARGET_FILE:grpc_echo_server> --samples=100 --warmup=10
                     --block=25 --sb3=0)
    set_tests_properties(bench.python_step_smoke
                         PROPERTIES LABELS bench TIMEOUT 60 ENVIRONMENT "PYTHONPATH=${GYMRPC_PYTHON_DIR}"
                                    FIXTURES_REQUIRED gymrpc_python_stubs)
  endif()
endif()
