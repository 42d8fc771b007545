# orientd: the gRPC server. A thin executable (src/main.cc) over orient_server_lib, which tests
# and tools may link too. Headers: include/orient/server/ (#include "orient/server/log.h").
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
# Debian's prometheus-cpp-dev (scripts/install-deps.sh): counters and the /metrics HTTP server.
find_package(prometheus-cpp CONFIG REQUIRED)

add_library(orient_server_lib
  src/batch_policy.cc
  src/convert_call.cc
  src/converter_cache.cc
  src/convert_stream_reactor.cc
  src/describe.cc
  src/detect_reactor.cc
  src/detect_session.cc
  src/health_service.cc
  src/limits.cc
  src/listener_watch.cc
  src/log.cc
  src/metrics.cc
  src/orient_service.cc
  src/proto_convert.cc
  src/security.cc
  src/status_mapping.cc
  src/stream_registry.cc
  src/stream_session.cc
  src/systemd_notify.cc
  src/token_auth.cc
  src/work_queue.cc
)
add_library(Orient::server ALIAS orient_server_lib)
target_include_directories(orient_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(orient_server_lib PRIVATE ORIENT_VERSION="${PROJECT_VERSION}")
target_link_libraries(orient_server_lib
  PUBLIC Orient::core Orient::proto Orient::base gRPC::grpc++
         absl::status absl::statusor absl::strings absl::str_format absl::span
         absl::synchronization absl::time absl::flat_hash_set absl::flat_hash_map
  PRIVATE prometheus-cpp::core prometheus-cpp::pull orient_warnings)

add_executable(orientd src/main.cc src/limits_flags.cc)
target_link_libraries(orientd PRIVATE
  orient_server_lib gRPC::grpc++_reflection absl::flags absl::flags_parse absl::flags_usage
  orient_warnings)
