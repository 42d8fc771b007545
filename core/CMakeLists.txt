# Orient::core — the rotation math. Plain C++ and Abseil: no gRPC, no protobuf.
# Public headers: include/orient/core/ (#include "orient/core/spec.h"), the only include root a
# user of the library sees, so core cannot reach a server or client header. The kernels and
# codecs under src/internal/ are private (#include "internal/batch.h" from src/).
add_library(orient_core
  src/axis_angle.cc
  src/continuity.cc
  src/detect.cc
  src/convert.cc
  src/euler.cc
  src/frames.cc
  src/quaternion.cc
  src/rotation_matrix.cc
  src/slerp.cc
  src/spec.cc
  src/spec_catalog.cc
  src/stream.cc
  src/internal/batch.cc
  src/internal/codec.cc
  src/internal/derive.cc
  src/internal/matrix_avx512.cc
  src/internal/nearest_rotation.cc
  src/internal/record.cc
)
add_library(Orient::core ALIAS orient_core)
target_include_directories(orient_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(orient_core
  PUBLIC Orient::base absl::status absl::statusor absl::strings absl::span
  PRIVATE $<BUILD_INTERFACE:orient_warnings>)
# No contraction into FMA (GCC's default for C++): the scalar reference and the three builds of
# the batch kernels compute the same bits. Private: no public header holds inline arithmetic,
# so a user of the library need not compile with it; code that includes the internal kernels
# gets it from Orient::core_internal.
target_compile_options(orient_core PRIVATE -ffp-contract=off)

# The batch kernels: -O3 for the vectoriser; no errno from sqrt and no trap semantics, so
# selects and sqrt vectorise. Not -ffast-math: IEEE order, NaN checks and -0 stay exact.
set_source_files_properties(src/internal/batch.cc src/internal/matrix_avx512.cc
  src/internal/record.cc PROPERTIES
  COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math")

# White-box access for the tests and benchmarks that hold the kernels to their scalar
# reference: the private headers (#include "internal/kernels.h"), compiled as core compiles
# them. Never installed.
add_library(orient_core_internal INTERFACE)
add_library(Orient::core_internal ALIAS orient_core_internal)
target_include_directories(orient_core_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(orient_core_internal INTERFACE orient_core)
target_compile_options(orient_core_internal INTERFACE -ffp-contract=off)
