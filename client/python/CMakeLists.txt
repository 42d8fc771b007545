# The `orient` Python package, assembled at build time in ${CMAKE_BINARY_DIR}/python:
#   python/orient/           the package sources from client/python/orient/
#   python/orient/_proto/    stubs generated here from proto/ by Debian's protoc and
#                            grpc_python_plugin (never committed), their imports rewritten to
#                            the private subpackage, plus health.desc (grpc.health.v1)
# so that `PYTHONPATH=build/python /usr/bin/python3 -c "import orient"` works after the build.
find_program(ORIENT_GRPC_PYTHON_PLUGIN grpc_python_plugin
             DOC "gRPC's protoc plugin for Python (Debian: protobuf-compiler-grpc)")
if(NOT ORIENT_GRPC_PYTHON_PLUGIN)
  message(WARNING "grpc_python_plugin not found (install protobuf-compiler-grpc): "
                  "the Python package is not built")
  return()
endif()

set(ORIENT_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL
    "where the orient Python package is assembled (put it on PYTHONPATH)")
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_stamp ${CMAKE_CURRENT_BINARY_DIR}/orient_python.stamp)

set(_protos)
foreach(_p IN LISTS ORIENT_PROTO_FILES)
  list(APPEND _protos ${ORIENT_PROTO_ROOT}/${_p})
endforeach()
set(_health ${ORIENT_HEALTH_PROTO_ROOT}/${ORIENT_HEALTH_PROTO_FILE})

file(GLOB _sources CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/orient/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/orient/py.typed
  ${CMAKE_CURRENT_SOURCE_DIR}/orient/_proto/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml
  ${CMAKE_CURRENT_SOURCE_DIR}/README.md)

add_custom_command(
  OUTPUT ${_stamp}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${_gen}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND protobuf::protoc
    --proto_path=${ORIENT_PROTO_ROOT}
    --python_out=${_gen} --pyi_out=${_gen} --grpc_python_out=${_gen}
    --plugin=protoc-gen-grpc_python=${ORIENT_GRPC_PYTHON_PLUGIN}
    ${_protos}
  # The health protocol goes into a descriptor set that the package loads into a private
  # pool, so that it never clashes with grpcio-health-checking's copy in the default pool.
  COMMAND protobuf::protoc
    --proto_path=${ORIENT_HEALTH_PROTO_ROOT}
    --descriptor_set_out=${_gen}/health.desc
    ${_health}
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/orient
    -DGEN_DIR=${_gen}
    -DOUT_DIR=${ORIENT_PYTHON_DIR}/orient
    -P ${CMAKE_CURRENT_SOURCE_DIR}/assemble.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
  DEPENDS ${_protos} ${_health} ${_sources} ${CMAKE_CURRENT_SOURCE_DIR}/assemble.cmake
          protobuf::protoc
  COMMENT "Assembling the orient Python package in ${ORIENT_PYTHON_DIR}"
  VERBATIM)
add_custom_target(orient_python ALL DEPENDS ${_stamp})
