# The clients: the C++ client library (cpp/), the `orient` CLI (cli/), the C++ sensor-log
# example (examples/), and the `orient` Python package assembled in ${CMAKE_BINARY_DIR}/python
# (python/). All of them talk to orientd through Orient::proto, which also carries the
# grpc.health.v1 stubs of the health calls.
if(NOT TARGET orient_proto)
  message(STATUS "client: Orient::proto is not available; skipping the clients")
  return()
endif()

find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

add_subdirectory(cpp)
add_subdirectory(cli)
add_subdirectory(examples)
add_subdirectory(python)
