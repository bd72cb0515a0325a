# The Node.js client (RemoteEnv, random_agent.js) and its tests, on @grpc/grpc-js and
# @grpc/proto-loader at the versions package-lock.json pins. npm installs them into the build
# directory, never the source tree; node finds them there through NODE_PATH (the client is
# CommonJS, which honours it).
if(NOT GYMRPC_BUILD_TESTS)
  return()
endif()

find_program(GYMRPC_NODE node)
find_program(GYMRPC_NPM npm)
if(NOT GYMRPC_NODE OR NOT GYMRPC_NPM)
  message(WARNING "node or npm not found: the Node.js client tests are not registered")
  return()
endif()

# The top level enables testing only after the directories before tests/ (this one among
# them), and a directory's tests are written only where testing is enabled.
enable_testing()

# npm ci works on the directory holding package.json; copies here (refreshed on change, which
# re-runs CMake) keep node_modules out of the source tree.
set(node_dir ${CMAKE_CURRENT_BINARY_DIR})
configure_file(package.json ${node_dir}/package.json COPYONLY)
configure_file(package-lock.json ${node_dir}/package-lock.json COPYONLY)

# CTest runs no build, so a fixture installs the locked packages before any test needs them.
# --ignore-scripts: the packages need no install scripts (protobufjs' only prints warnings), so
# none of their code runs at install time.
add_test(NAME node.npm_ci
         COMMAND ${GYMRPC_NPM} ci --no-audit --no-fund --ignore-scripts
         WORKING_DIRECTORY ${node_dir})
set_tests_properties(node.npm_ci PROPERTIES FIXTURES_SETUP gymrpc_node_modules TIMEOUT 300)

set(node_env "NODE_PATH=${node_dir}/node_modules" "GYMRPC_SERVER=$<TARGET_FILE:gymrpc-server>")
set(node_fixtures gymrpc_node_modules)
# With Debian's Python and the generated stubs, the agent test also plays the Python agent's
# episode and compares the two.
if(GYMRPC_SYSTEM_PYTHON AND TARGET gymrpc_python_stubs)
  list(APPEND node_env "GYMRPC_PYTHON=${GYMRPC_SYSTEM_PYTHON}"
       "GYMRPC_PY_EXAMPLE=${PROJECT_SOURCE_DIR}/examples/random_agent.py"
       "PYTHONPATH=${GYMRPC_PYTHON_DIR}")
  list(APPEND node_fixtures gymrpc_python_stubs)
endif()

# The generator needs no package and no server.
add_test(NAME node.rng
         COMMAND ${GYMRPC_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/rng.test.js
         WORKING_DIRECTORY ${node_dir})
set_tests_properties(node.rng PROPERTIES TIMEOUT 60)

add_test(NAME node.random_agent
         COMMAND ${GYMRPC_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/random_agent.test.js
         WORKING_DIRECTORY ${node_dir})
set_tests_properties(node.random_agent PROPERTIES ENVIRONMENT "${node_env}"
                                                  FIXTURES_REQUIRED "${node_fixtures}"
                                                  TIMEOUT 300)
