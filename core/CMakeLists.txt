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
  internal/batch.cc
  internal/codec.cc
  internal/matrix_avx512.cc
  internal/nearest_rotation.cc
)
add_library(orient::core ALIAS orient_core)
target_include_directories(orient_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orient_core
  PUBLIC absl::status absl::statusor absl::strings absl::span
  PRIVATE orient::warnings)
# No contraction into FMA (GCC's default for C++): the scalar reference, the three builds of
# the batch kernels, and whoever includes the inline kernels compute the same bits.
target_compile_options(orient_core PUBLIC -ffp-contract=off)

# The batch kernels: -O3 for the vectoriser; no errno from sqrt and no trap semantics, so
# selects and sqrt vectorise. Not -ffast-math: IEEE order, NaN checks and -0 stay exact.
set_source_files_properties(internal/batch.cc internal/matrix_avx512.cc PROPERTIES COMPILE_OPTIONS
  "-O3;-fno-math-errno;-fno-trapping-math")
