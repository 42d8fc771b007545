# Shared test helpers (matchers, tolerances, random rotations): header-only.
add_library(orient_testing INTERFACE)
add_library(orient::testing ALIAS orient_testing)
target_include_directories(orient_testing INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(orient_testing INTERFACE orient::core GTest::gtest GTest::gmock)
