# Orient::client — the C++ client library (StatusOr, deadlines, a checked ConvertStream).
# Headers: include/orient/client/ (#include "orient/client/orient_client.h").

# grpc.health.v1 stubs for the health calls, generated into the build tree.
set(_health_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_health_proto ${ORIENT_HEALTH_PROTO_ROOT}/${ORIENT_HEALTH_PROTO_FILE})
set(_health_out
  ${_health_gen}/grpc/health/v1/health.pb.cc ${_health_gen}/grpc/health/v1/health.pb.h
  ${_health_gen}/grpc/health/v1/health.grpc.pb.cc ${_health_gen}/grpc/health/v1/health.grpc.pb.h)
add_custom_command(
  OUTPUT ${_health_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_health_gen}
  COMMAND protobuf::protoc
    --proto_path=${ORIENT_HEALTH_PROTO_ROOT}
    --cpp_out=${_health_gen}
    --grpc_out=${_health_gen}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${_health_proto}
  DEPENDS ${_health_proto} protobuf::protoc gRPC::grpc_cpp_plugin
  COMMENT "protoc ${ORIENT_HEALTH_PROTO_FILE} (client)"
  VERBATIM)
add_library(orient_client_health_proto ${_health_out})
target_include_directories(orient_client_health_proto SYSTEM PUBLIC ${_health_gen})
target_link_libraries(orient_client_health_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)

add_library(orient_client
  src/convert_stream.cc
  src/orient_client.cc
  src/status.cc
)
add_library(Orient::client ALIAS orient_client)
target_include_directories(orient_client
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(orient_client
  PUBLIC Orient::proto Orient::base orient_client_health_proto gRPC::grpc++
         absl::status absl::statusor absl::strings absl::synchronization absl::time absl::span
  PRIVATE orient_warnings)
