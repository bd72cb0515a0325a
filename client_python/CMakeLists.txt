# The Python client, assembled at build time in ${GYMRPC_PYTHON_DIR}/gymrpc: the hand-written
# package of this directory (gymrpc/*.py), copied, and beside it the stubs generated from
# proto/ into gymrpc/v1, for Debian's python3-grpcio and python3-protobuf. Put
# ${GYMRPC_PYTHON_DIR} on PYTHONPATH.
set(GYMRPC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Generated Python packages")
set(out ${GYMRPC_PYTHON_DIR}/gymrpc/v1)

set(generated ${out}/__init__.py)
foreach(proto ${GYMRPC_PROTO_FILES})
  get_filename_component(name ${proto} NAME_WE)
  list(APPEND generated ${out}/${name}_pb2.py ${out}/${name}_pb2_grpc.py)
endforeach()

if(NOT GRPC_PYTHON_PLUGIN)
  message(WARNING "grpc_python_plugin not found: the Python stubs are not generated")
  return()
endif()

add_custom_command(
  OUTPUT ${generated}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
  COMMAND protobuf::protoc -I ${PROJECT_SOURCE_DIR}/proto --python_out=${GYMRPC_PYTHON_DIR}
          --grpc_out=${GYMRPC_PYTHON_DIR} --plugin=protoc-gen-grpc=${GRPC_PYTHON_PLUGIN}
          ${GYMRPC_PROTO_FILES}
  COMMAND ${CMAKE_COMMAND} -E touch ${out}/__init__.py
  DEPENDS ${GYMRPC_PROTO_FILES}
  COMMENT "Generating the Python stubs of gymrpc.v1"
  VERBATIM
)

# The hand-written modules, one per concept. Copied rather than linked, so the build directory
# is a complete package to run from or to install; each copy depends on its source (and on this
# file, which once made an empty gymrpc/__init__.py in its place).
set(GYMRPC_PYTHON_MODULES
    __init__.py base.py compat.py connection.py errors.py reconnect.py remote_env.py
    registration.py space_proto.py spaces.py spec.py structs.py tensors.py transport.py
    vector_env.py vector_info.py)
# A module missing from the list would be missing from the package: refuse to configure.
file(GLOB found RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/gymrpc
     ${CMAKE_CURRENT_SOURCE_DIR}/gymrpc/[a-z_]*.py)
list(SORT found)
set(listed ${GYMRPC_PYTHON_MODULES})
list(SORT listed)
if(NOT found STREQUAL listed)
  message(FATAL_ERROR "client_python/gymrpc holds ${found}, but GYMRPC_PYTHON_MODULES in "
                      "client_python/CMakeLists.txt lists ${listed}: list every module")
endif()
set(copied)
foreach(module ${GYMRPC_PYTHON_MODULES})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/gymrpc/${module})
  set(copy ${GYMRPC_PYTHON_DIR}/gymrpc/${module})
  add_custom_command(
    OUTPUT ${copy}
    COMMAND ${CMAKE_COMMAND} -E copy ${source} ${copy}
    DEPENDS ${source} ${CMAKE_CURRENT_LIST_FILE}
    COMMENT "Copying the Python client's gymrpc/${module}"
    VERBATIM
  )
  list(APPEND copied ${copy})
endforeach()

# One target for the whole package, stubs and client (its name predates the client).
add_custom_target(gymrpc_python_stubs ALL DEPENDS ${generated} ${copied})
