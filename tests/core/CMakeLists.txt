# Core library tests. One executable per header; Eigen 3.4 is the independent oracle.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

function(orient_core_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE Orient::core Orient::testing Eigen3::Eigen
                        GTest::gtest GTest::gmock GTest::gtest_main orient_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

orient_core_test(quaternion_test)
orient_core_test(rotation_matrix_test)
orient_core_test(euler_test)
orient_core_test(axis_angle_test)
orient_core_test(frames_test)
orient_core_test(spec_test)
orient_core_test(convert_test)
orient_core_test(stream_test)
orient_core_test(batch_test)
# The batch kernels against their scalar reference: white-box.
target_link_libraries(batch_test PRIVATE Orient::core_internal)
# Records (docs/conventions.md §8): the grammar, and the maths against the Eigen oracle;
# record_test also checks SmallestEigenvalue, white-box.
orient_core_test(record_spec_test)
orient_core_test(record_test)
target_link_libraries(record_test PRIVATE Orient::core_internal)
# Derived angular velocity and mean resampling (docs/conventions.md §9) against analytic motions
# and Eigen; white-box for the estimator and the chordal mean (core/src/internal/derive.h).
orient_core_test(derive_test)
target_link_libraries(derive_test PRIVATE Orient::core_internal)
orient_core_test(mean_test)
target_link_libraries(mean_test PRIVATE Orient::core_internal)
# Detect (orient/core/detect.h): synthetic logs in known conventions, every wrong reading tried.
orient_core_test(detect_test)
target_compile_definitions(detect_test PRIVATE ORIENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Detect on the real PX4 and EuRoC logs, rewritten into every convention with Eigen.
orient_core_test(detect_real_test)
target_compile_definitions(detect_real_test PRIVATE ORIENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
