# Orient::base — what every part of Orient shares and none of them owns: the status macros
# (#include "orient/base/status_macros.h", usable without linking the core), the reader of a
# file named by a flag and the reader of a token file, which orientd and the orient CLI both
# use. No math, no network.
add_library(orient_base src/flag_file.cc src/token_file.cc)
add_library(Orient::base ALIAS orient_base)
target_include_directories(orient_base
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(orient_base
  PUBLIC absl::status absl::statusor absl::strings
  PRIVATE $<BUILD_INTERFACE:orient_warnings>)
