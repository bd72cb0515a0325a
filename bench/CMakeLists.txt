# Benchmarks (Google Benchmark, Debian's libbenchmark-dev). Not tests: nothing here asserts a time.
find_package(benchmark CONFIG REQUIRED)

add_executable(env_step_bench env_step_bench.cc)
target_link_libraries(env_step_bench PRIVATE gymrpc_physics benchmark::benchmark)
gymrpc_set_warnings(env_step_bench)

add_executable(nn_bench nn_bench.cc)
target_link_libraries(nn_bench PRIVATE gymrpc_nn benchmark::benchmark)
gymrpc_set_warnings(nn_bench)
