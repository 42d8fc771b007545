# orientd as a gRPC tool sees it (grpcurl, Postman, Evans): test_reflection.py knows no proto of
# Orient's and imports nothing of the orient package; it discovers every service by server
# reflection, builds its messages from the descriptors it received and calls them. Its only
# stubs are grpc.reflection.v1alpha's (gRPC 1.51's C++ server speaks v1alpha), generated here
# from Debian's grpc-proto by the build's protoc.
find_package(Protobuf REQUIRED)
find_program(ORIENT_GRPC_PYTHON_PLUGIN grpc_python_plugin)
set(_proto_dir ${ORIENT_GRPC_PROTO_DIR}/grpc/reflection/v1alpha)
if(NOT ORIENT_GRPC_PYTHON_PLUGIN OR NOT EXISTS ${_proto_dir}/reflection.proto)
  message(WARNING "tests/reflection: no grpc_python_plugin or grpc-proto's reflection.proto; "
                  "the reflection test is not built")
  return()
endif()
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
# Imported as top-level modules reflection_pb2 and reflection_pb2_grpc (under its full path
# the generated code would import from the `grpc` package, which is grpcio's).
add_custom_command(
  OUTPUT ${_gen}/reflection_pb2.py ${_gen}/reflection_pb2_grpc.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND protobuf::protoc --proto_path=${_proto_dir} --python_out=${_gen}
    --grpc_python_out=${_gen} --plugin=protoc-gen-grpc_python=${ORIENT_GRPC_PYTHON_PLUGIN}
    ${_proto_dir}/reflection.proto
  DEPENDS ${_proto_dir}/reflection.proto protobuf::protoc
  COMMENT "protoc grpc/reflection/v1alpha/reflection.proto (Python, for tests/reflection)"
  VERBATIM)
add_custom_target(orient_reflection_test_stubs ALL
  DEPENDS ${_gen}/reflection_pb2.py ${_gen}/reflection_pb2_grpc.py)

set(ORIENT_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python that runs the pytest suite")
add_test(NAME reflection.test_reflection
  COMMAND ${ORIENT_TEST_PYTHON} -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_reflection.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# PYTHONPATH: the stubs and the stdlib-only orientd harness of tests/python; not the package.
set_tests_properties(reflection.test_reflection PROPERTIES
  ENVIRONMENT "PYTHONPATH=${_gen}:${PROJECT_SOURCE_DIR}/tests/python;ORIENTD=$<TARGET_FILE:orientd>;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 120
  LABELS "reflection;python")
