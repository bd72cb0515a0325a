add_executable(random_agent random_agent.cc)
target_link_libraries(random_agent PRIVATE gymrpc_client absl::strings)
gymrpc_set_warnings(random_agent)
