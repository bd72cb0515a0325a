# Vocabulary types shared by the environments, the server and the client.
add_library(gymrpc_common
  atomic_file.cc
  env_spec.cc
  message_text.cc
  rng.cc
  space.cc
  tensor.cc
  tensor_value.cc
  text_file.cc
  thread_pool.cc
  value.cc
)
target_include_directories(gymrpc_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include>)
target_link_libraries(gymrpc_common PUBLIC absl::status absl::statusor absl::strings
                                            absl::function_ref Threads::Threads)
gymrpc_set_warnings(gymrpc_common)
