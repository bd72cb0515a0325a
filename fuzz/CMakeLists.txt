# The libFuzzer target over the service's handlers, and the program that writes its seed
# corpus. Built only with -DGYMRPC_FUZZ=ON and clang (scripts/fuzz does both).
add_executable(env_handlers_fuzzer env_handlers_fuzzer.cc)
target_link_libraries(env_handlers_fuzzer PRIVATE gymrpc_server_lib)
target_link_options(env_handlers_fuzzer PRIVATE -fsanitize=fuzzer)
gymrpc_set_warnings(env_handlers_fuzzer)

add_executable(write_seed_corpus write_seed_corpus.cc)
target_link_libraries(write_seed_corpus PRIVATE gymrpc_server_lib)
gymrpc_set_warnings(write_seed_corpus)
