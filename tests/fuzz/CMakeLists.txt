# Fuzz targets (docs/reliability.md). Each is a LLVMFuzzerTestOneInput in <name>_fuzz.cc with
# its corpus in corpus/<name>/. In a normal build (g++) they link replay_main.cc and ctest
# replays the corpus (fuzz.<name>.corpus); with -DORIENT_FUZZ=ON and clang (`make fuzz`,
# build dir build-fuzz) they link libFuzzer instead, and ctest replays the corpus the same way.
# The csv target compiles client/cli/src/csv.cc itself, so it needs no gRPC or protobuf.
add_library(orient_fuzz_replay OBJECT replay_main.cc)
target_link_libraries(orient_fuzz_replay PRIVATE orient_warnings)

# All fuzz targets, for `cmake --build --target orient_fuzzers`.
add_custom_target(orient_fuzzers)

function(orient_fuzz_target name)
  add_executable(${name}_fuzz ${name}_fuzz.cc ${ARGN})
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR}
                             ${CMAKE_CURRENT_SOURCE_DIR}/third_party)
  target_link_libraries(${name}_fuzz PRIVATE Orient::core orient_warnings)
  if(ORIENT_FUZZ)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(${name}_fuzz PRIVATE orient_fuzz_replay)
  endif()
  add_dependencies(orient_fuzzers ${name}_fuzz)
  add_test(NAME fuzz.${name}.corpus
           COMMAND ${name}_fuzz -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name}.corpus PROPERTIES TIMEOUT 120 LABELS fuzz)
endfunction()

orient_fuzz_target(spec)
orient_fuzz_target(convert)
target_link_libraries(convert_fuzz PRIVATE absl::str_format)
orient_fuzz_target(csv ${PROJECT_SOURCE_DIR}/client/cli/src/csv.cc)
target_include_directories(csv_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/client/cli/include)
target_link_libraries(csv_fuzz PRIVATE absl::status absl::strings absl::span)
orient_fuzz_target(detect)
