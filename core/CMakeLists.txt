# orient::core — the rotation math. Plain C++ and Abseil: no gRPC, no protobuf.
add_library(orient_core
  axis_angle.cc
  continuity.cc
  convert.cc
  euler.cc
  frames.cc
  quaternion.cc
  rotation_matrix.cc
  slerp.cc
  spec.cc
  stream.cc
  internal/codec.cc
  internal/nearest_rotation.cc
)
add_library(orient::core ALIAS orient_core)
target_include_directories(orient_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orient_core
  PUBLIC absl::status absl::statusor absl::strings absl::span
  PRIVATE orient::warnings)
