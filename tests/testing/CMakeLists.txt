# Shared test helpers (matchers, tolerances, random rotations, the Eigen oracle): header-only.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(orient_testing INTERFACE)
add_library(Orient::testing ALIAS orient_testing)
target_include_directories(orient_testing INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(orient_testing INTERFACE Orient::core Eigen3::Eigen GTest::gtest
                      GTest::gmock absl::strings absl::str_format)
