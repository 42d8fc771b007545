# Orient::client — the C++ client library (StatusOr, deadlines, a checked ConvertStream).
# Headers: include/orient/client/ (#include "orient/client/orient_client.h"). The health
# stubs it uses are Orient::proto's.

add_library(orient_client
  src/convert_stream.cc
  src/detect.cc
  src/orient_client.cc
  src/status.cc
)
add_library(Orient::client ALIAS orient_client)
target_include_directories(orient_client
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(orient_client
  PUBLIC Orient::proto Orient::base gRPC::grpc++
         absl::status absl::statusor absl::strings absl::synchronization absl::time absl::span
  PRIVATE $<BUILD_INTERFACE:orient_warnings>)
