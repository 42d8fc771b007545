# The clients: the C++ client library (cpp/), the `orient` CLI (cli/), the C++ sensor-log
# example (examples/), and the `orient` Python package assembled in ${CMAKE_BINARY_DIR}/python
# (python/). All of them talk to orientd through Orient::proto.
if(NOT TARGET orient_proto)
  message(STATUS "client: Orient::proto is not available; skipping the clients")
  return()
endif()

# The standard gRPC health-checking protocol (grpc.health.v1), which orientd serves. Debian
# ships no generated client stubs for it, so the clients compile this copy of its interface.
set(ORIENT_HEALTH_PROTO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/proto CACHE INTERNAL
    "import root of grpc.health.v1 for the clients")
set(ORIENT_HEALTH_PROTO_FILE grpc/health/v1/health.proto CACHE INTERNAL
    "the health .proto, relative to ORIENT_HEALTH_PROTO_ROOT")

find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

add_subdirectory(cpp)
add_subdirectory(cli)
add_subdirectory(examples)
add_subdirectory(python)
