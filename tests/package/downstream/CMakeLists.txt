# A project of a gymrpc user: it finds the installed package and links gymrpc::client and the RL
# library's gymrpc::train, as the README says. tests/package/package_test.sh builds it against a
# fresh `cmake --install`.
cmake_minimum_required(VERSION 3.25)
project(gymrpc_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gymrpc 0.1 REQUIRED)
if(NOT EXISTS ${gymrpc_PROTO_DIR}/gymrpc/v1/env_service.proto)
  message(FATAL_ERROR "the package's proto files are not in gymrpc_PROTO_DIR=${gymrpc_PROTO_DIR}")
endif()

add_executable(play_taxi play_taxi.cc)
target_link_libraries(play_taxi PRIVATE gymrpc::client)

add_executable(train_taxi train_taxi.cc)
target_link_libraries(train_taxi PRIVATE gymrpc::train)
