# orientd: the gRPC server. A thin executable (main.cc) over orient_server_lib, which tests and
# tools may link too.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
# Debian's prometheus-cpp-dev (scripts/install-deps.sh): counters and the /metrics HTTP server.
find_package(prometheus-cpp CONFIG REQUIRED)

add_library(orient_server_lib
  convert_stream_reactor.cc
  describe.cc
  limits.cc
  listener_watch.cc
  flag_file.cc
  log.cc
  metrics.cc
  orient_service.cc
  proto_convert.cc
  security.cc
  status_mapping.cc
  stream_registry.cc
  token_auth.cc
  work_queue.cc
)
add_library(orient::server ALIAS orient_server_lib)
target_include_directories(orient_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(orient_server_lib PRIVATE ORIENT_VERSION="${PROJECT_VERSION}")
target_link_libraries(orient_server_lib
  PUBLIC orient::core orient::proto gRPC::grpc++
         absl::status absl::statusor absl::strings absl::str_format absl::span
         absl::synchronization absl::time absl::flat_hash_set
  PRIVATE prometheus-cpp::core prometheus-cpp::pull orient::warnings)

add_executable(orientd main.cc limits_flags.cc)
target_link_libraries(orientd PRIVATE
  orient_server_lib gRPC::grpc++_reflection absl::flags absl::flags_parse absl::flags_usage
  orient::warnings)
