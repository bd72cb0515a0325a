cmake_minimum_required(VERSION 3.25)
project(gymrpc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GYMRPC_BUILD_TESTS "Build the tests" ON)
option(GYMRPC_WERROR "Treat compiler warnings as errors" OFF)
# Sanitizers for every target, e.g. "address,undefined" or "thread" (GCC's -fsanitize list);
# empty: none. A sanitizer finding fails the run: no recovery, a report and a non-zero exit.
set(GYMRPC_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), e.g. address,undefined")
if(GYMRPC_SANITIZE)
  add_compile_options(-fsanitize=${GYMRPC_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${GYMRPC_SANITIZE})
endif()

# The instruction set to compile for (-march=...), e.g. "x86-64-v3" (AVX2 and FMA) or "native";
# empty: the compiler's default, which every x86-64 CPU runs. Eigen picks its kernels at compile
# time, so this is what gives the agents' matrix products AVX2; FMA rounds differently, so the
# learning tests' fixed-seed figures were measured with the default.
set(GYMRPC_MARCH "" CACHE STRING "Instruction set to compile for (-march=...), e.g. x86-64-v3")
if(GYMRPC_MARCH)
  add_compile_options(-march=${GYMRPC_MARCH})
endif()

# The libFuzzer target (fuzz/); needs clang. Every target gets the fuzzer's coverage
# instrumentation, so that it sees into the handlers it drives.
option(GYMRPC_FUZZ "Build the fuzz targets (clang only)" OFF)
if(GYMRPC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GYMRPC_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GymrpcWarnings)

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
# Protobuf in module mode: Debian's protobuf ships no CMake config of its own.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(glog CONFIG REQUIRED)
find_package(gflags CONFIG REQUIRED)
# The server's metrics (--metrics_address): Debian's prometheus-cpp-dev, core and pull.
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
# Bullet through pkg-config: Debian's BulletConfig.cmake is broken, and bullet-float64 brings
# the -DBT_USE_DOUBLE_PRECISION that must match the library.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

find_program(GYMRPC_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin)

add_subdirectory(common)
add_subdirectory(proto)
add_subdirectory(wire)
add_subdirectory(envs)
add_subdirectory(server)
add_subdirectory(client_cpp)
add_subdirectory(rl)
add_subdirectory(client_python)
add_subdirectory(client_node)
add_subdirectory(examples)
add_subdirectory(bench)
if(GYMRPC_FUZZ)
  add_subdirectory(fuzz)
endif()
include(GymrpcInstall)

if(GYMRPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
