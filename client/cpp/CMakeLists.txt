# orient::client — the C++ client library (StatusOr, deadlines, a checked ConvertStream);
# orient::cli — the `orient` subcommands; and the `orient` binary (build/bin/orient).

# grpc.health.v1 stubs for the health subcommand, generated into the build tree.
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
  convert_stream.cc
  orient_client.cc
  status.cc
)
add_library(orient::client ALIAS orient_client)
target_include_directories(orient_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orient_client
  PUBLIC orient::proto orient_client_health_proto gRPC::grpc++
         absl::status absl::statusor absl::strings absl::synchronization absl::time absl::span
  PRIVATE orient::warnings)

add_library(orient_cli_lib
  convert_command.cc
  csv.cc
  time_column.cc
  info_commands.cc
)
add_library(orient::cli ALIAS orient_cli_lib)
target_include_directories(orient_cli_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orient_cli_lib
  PUBLIC orient::client absl::status absl::strings absl::span
  PRIVATE absl::str_format absl::synchronization absl::time orient::warnings)

add_executable(orient_cli main.cc)
set_target_properties(orient_cli PROPERTIES OUTPUT_NAME orient)
target_link_libraries(orient_cli
  PRIVATE orient::cli absl::flags absl::flags_parse absl::flags_usage orient::warnings)
