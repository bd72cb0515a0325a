# Interop tests: Python clients, on the stubs generated from proto/, against the real
# gymrpc-server. They need Debian's interpreter, which has python3-grpcio, python3-protobuf and
# python3-numpy.
if(NOT GYMRPC_SYSTEM_PYTHON)
  message(WARNING "/usr/bin/python3 not found: the Python interop tests are not registered")
  return()
endif()
if(NOT TARGET gymrpc_python_stubs)
  message(WARNING "the Python stubs are not generated: the Python interop tests are not "
                  "registered")
  return()
endif()

# CTest runs no build, so a fixture brings the stubs up to date (a no-op when they are) before
# any test imports them.
add_test(NAME interop.python_stubs
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --config $<CONFIG>
                 --target gymrpc_python_stubs)
set_tests_properties(interop.python_stubs PROPERTIES FIXTURES_SETUP gymrpc_python_stubs)

add_test(NAME interop.taxi_python
         COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/taxi_interop_test.py)
set_tests_properties(
  interop.taxi_python
  PROPERTIES ENVIRONMENT "PYTHONPATH=${GYMRPC_PYTHON_DIR};GYMRPC_SERVER=$<TARGET_FILE:gymrpc-server>"
             FIXTURES_REQUIRED gymrpc_python_stubs
             TIMEOUT 120)

add_test(NAME interop.examples
         COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.py)
set_tests_properties(
  interop.examples
  PROPERTIES ENVIRONMENT
             "PYTHONPATH=${GYMRPC_PYTHON_DIR};GYMRPC_SERVER=$<TARGET_FILE:gymrpc-server>;GYMRPC_CPP_EXAMPLE=$<TARGET_FILE:random_agent>;GYMRPC_RENDER_EXAMPLE=$<TARGET_FILE:render_episode>;GYMRPC_PID_EXAMPLE=$<TARGET_FILE:pid_baseline>;GYMRPC_TRAIN=$<TARGET_FILE:gymrpc-train>;GYMRPC_Q_LEARNING_EXAMPLE=$<TARGET_FILE:q_learning_taxi>;GYMRPC_VALUE_ITERATION_EXAMPLE=$<TARGET_FILE:value_iteration_grid_world>;GYMRPC_DQN_EXAMPLE=$<TARGET_FILE:dqn_cart_pole>;GYMRPC_DDPG_EXAMPLE=$<TARGET_FILE:ddpg_pendulum>;GYMRPC_DDPG_ELEVATOR_EXAMPLE=$<TARGET_FILE:ddpg_elevator>;GYMRPC_PY_EXAMPLE=${PROJECT_SOURCE_DIR}/examples/random_agent.py;GYMRPC_PY_Q_LEARNING_EXAMPLE=${PROJECT_SOURCE_DIR}/examples/q_learning_taxi.py"
             FIXTURES_REQUIRED gymrpc_python_stubs
             TIMEOUT 300)

# The Python client (client_python/gymrpc): its spaces, tensors and infos alone, then against
# the real server (RemoteEnv, RemoteVectorEnv, and with a fake gymnasium on the path).
foreach(name spaces client vector_env gymnasium reconnect semantics lifetime anchors)
  add_test(NAME interop.python_${name}
           COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_${name}_test.py)
  set_tests_properties(
    interop.python_${name}
    PROPERTIES ENVIRONMENT
               "PYTHONPATH=${GYMRPC_PYTHON_DIR};GYMRPC_SERVER=$<TARGET_FILE:gymrpc-server>"
               FIXTURES_REQUIRED gymrpc_python_stubs
               TIMEOUT 120)
endforeach()

# `pip install ./client_python` into a fresh virtual environment, offline, and the installed
# package on its own (no PYTHONPATH): its stubs, and an episode of the example.
add_test(NAME interop.python_install
         COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_install_test.py)
set_tests_properties(
  interop.python_install
  PROPERTIES ENVIRONMENT
             "PYTHONPATH=${GYMRPC_PYTHON_DIR};GYMRPC_SERVER=$<TARGET_FILE:gymrpc-server>;GYMRPC_PY_EXAMPLE=${PROJECT_SOURCE_DIR}/examples/random_agent.py"
             FIXTURES_REQUIRED gymrpc_python_stubs
             TIMEOUT 300)

add_test(NAME interop.plot_learning_curve
         COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_learning_curve_test.py)
set_tests_properties(interop.plot_learning_curve PROPERTIES TIMEOUT 120)

add_test(NAME interop.plot_episode
         COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_episode_test.py)
set_tests_properties(interop.plot_episode PROPERTIES TIMEOUT 120)

add_test(NAME interop.plot_sweep
         COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_sweep_test.py)
set_tests_properties(interop.plot_sweep PROPERTIES TIMEOUT 120)

add_test(NAME interop.deploy COMMAND ${GYMRPC_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.py)
set_tests_properties(
  interop.deploy
  PROPERTIES ENVIRONMENT
             "PYTHONPATH=${GYMRPC_PYTHON_DIR};GYMRPC_SERVER=$<TARGET_FILE:gymrpc-server>;GYMRPC_TRAIN=$<TARGET_FILE:gymrpc-train>;GYMRPC_HEALTH_CHECK=$<TARGET_FILE:gymrpc-health-check>"
             FIXTURES_REQUIRED gymrpc_python_stubs
             TIMEOUT 300)
