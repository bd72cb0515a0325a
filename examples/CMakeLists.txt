add_executable(random_agent random_agent.cc)
target_link_libraries(random_agent PRIVATE gymrpc_client gflags)
gymrpc_set_warnings(random_agent)

add_executable(render_episode render_episode.cc)
target_link_libraries(render_episode PRIVATE gymrpc_client gflags absl::str_format)
gymrpc_set_warnings(render_episode)

add_executable(pid_baseline pid_baseline.cc)
target_link_libraries(pid_baseline PRIVATE gymrpc_client gflags)
gymrpc_set_warnings(pid_baseline)

add_executable(q_learning_taxi q_learning_taxi.cc)
target_link_libraries(q_learning_taxi PRIVATE gymrpc_train gflags)
gymrpc_set_warnings(q_learning_taxi)
