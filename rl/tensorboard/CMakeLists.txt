# TensorBoard event files of the training loop's scalars, and a reader for them.
add_library(gymrpc_tensorboard crc32c.cc event_reader.cc event_writer.cc)
target_link_libraries(gymrpc_tensorboard PUBLIC gymrpc_common protobuf::libprotobuf)
# event.pb.h is generated beside this file in the build tree, included as
# "rl/tensorboard/event.pb.h"; an installed one lies under gymrpc_common's include/.
target_include_directories(gymrpc_tensorboard PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}>)
protobuf_generate(TARGET gymrpc_tensorboard LANGUAGE cpp
                  PROTOS ${CMAKE_CURRENT_SOURCE_DIR}/event.proto
                  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
gymrpc_set_warnings(gymrpc_tensorboard)
add_library(gymrpc::tensorboard ALIAS gymrpc_tensorboard)
