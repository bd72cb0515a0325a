# Python stubs generated from proto/ at build time into ${GYMRPC_PYTHON_DIR}/gymrpc/v1, for
# Debian's python3-grpcio and python3-protobuf. Put ${GYMRPC_PYTHON_DIR} on PYTHONPATH.
set(GYMRPC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Generated Python packages")
set(out ${GYMRPC_PYTHON_DIR}/gymrpc/v1)

set(generated ${out}/__init__.py ${GYMRPC_PYTHON_DIR}/gymrpc/__init__.py)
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
  COMMAND ${CMAKE_COMMAND} -E touch ${out}/__init__.py ${GYMRPC_PYTHON_DIR}/gymrpc/__init__.py
  DEPENDS ${GYMRPC_PROTO_FILES}
  COMMENT "Generating the Python stubs of gymrpc.v1"
  VERBATIM
)
add_custom_target(gymrpc_python_stubs ALL DEPENDS ${generated})
