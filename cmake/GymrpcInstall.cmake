# `cmake --install`: the programs (gymrpc-server, gymrpc-train, gymrpc-sweep,
# gymrpc-health-check), and the C++ client library and the RL library as a CMake package, so
# that another project does
#   find_package(gymrpc REQUIRED)
#   target_link_libraries(my_trainer PRIVATE gymrpc::client)  # RemoteEnv, RemoteVectorEnv, ...
#   target_link_libraries(my_trainer PRIVATE gymrpc::train)   # agents, networks, Train, ...
# with their headers (included as in this tree, "client_cpp/remote_env.h", "rl/agents/dqn.h"),
# the generated gymrpc/v1 and rl/tensorboard headers and the .proto files (share/gymrpc/proto)
# beside them. The RL library is four targets, as in the tree, so that a project takes only what
# it uses: gymrpc::nn (networks, losses, Adam: Eigen, no gRPC), gymrpc::agents (on gymrpc::nn),
# gymrpc::tensorboard (event files) and gymrpc::train (the loops, checkpoints, flags: on all of
# them and gymrpc::client). gymrpc-sweep's own library stays inside the tool.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS gymrpc-server gymrpc-train gymrpc-episode gymrpc-sweep gymrpc-health-check
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# gymrpc-sweep draws its heatmaps with it (sweep_main.cc looks here when the source tree is gone).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/gymrpc)

set_target_properties(gymrpc_client PROPERTIES EXPORT_NAME client)
set_target_properties(gymrpc_common PROPERTIES EXPORT_NAME common)
set_target_properties(gymrpc_wire PROPERTIES EXPORT_NAME wire)
set_target_properties(gymrpc_proto PROPERTIES EXPORT_NAME proto)
set_target_properties(gymrpc_nn PROPERTIES EXPORT_NAME nn)
set_target_properties(gymrpc_agents PROPERTIES EXPORT_NAME agents)
set_target_properties(gymrpc_tensorboard PROPERTIES EXPORT_NAME tensorboard)
set_target_properties(gymrpc_train PROPERTIES EXPORT_NAME train)
install(TARGETS gymrpc_client gymrpc_common gymrpc_wire gymrpc_proto gymrpc_nn gymrpc_agents
                gymrpc_tensorboard gymrpc_train EXPORT gymrpcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gymrpcTargets NAMESPACE gymrpc:: FILE gymrpcTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gymrpc)

# The libraries' public headers and those they include, by their paths in the tree.
file(GLOB client_headers ${PROJECT_SOURCE_DIR}/client_cpp/*.h)
file(GLOB common_headers ${PROJECT_SOURCE_DIR}/common/*.h)
install(FILES ${client_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/client_cpp)
install(FILES ${common_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/common)
foreach(rl_part agents nn tensorboard train)
  file(GLOB rl_headers ${PROJECT_SOURCE_DIR}/rl/${rl_part}/*.h)
  install(FILES ${rl_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rl/${rl_part})
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/rl/tensorboard/event.pb.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rl/tensorboard)
install(FILES ${PROJECT_SOURCE_DIR}/wire/convert.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wire)
install(DIRECTORY ${PROJECT_BINARY_DIR}/proto/gymrpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(FILES ${GYMRPC_PROTO_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/gymrpc/proto/gymrpc/v1)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gymrpcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/gymrpcConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gymrpc
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gymrpcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gymrpcConfig.cmake
              ${PROJECT_BINARY_DIR}/gymrpcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gymrpc)
