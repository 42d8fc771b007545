# Tests of the clients: the CLI and the C++ client library end to end against the real orientd
# (started on a free loopback port by subprocess.h), the loss checks against a misbehaving fake
# server, the CSV code alone, and the sensor-log sample on a short input.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

add_library(orient_client_testing STATIC subprocess.cc)
target_include_directories(orient_client_testing PUBLIC ${PROJECT_SOURCE_DIR})
# The binaries under test, by path; built before the tests.
target_compile_definitions(orient_client_testing PUBLIC
  ORIENT_TEST_ORIENTD="$<TARGET_FILE:orientd>"
  ORIENT_TEST_CLI="$<TARGET_FILE:orient_cli>"
  ORIENT_TEST_SENSOR_LOG="$<TARGET_FILE:orient_sensor_log>"
  ORIENT_TEST_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/client/examples/data"
  ORIENT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(orient_client_testing orientd orient_cli orient_sensor_log)
target_link_libraries(orient_client_testing
  PUBLIC absl::status absl::statusor absl::strings absl::time GTest::gtest
  PRIVATE orient_warnings)

# Targets are prefixed client_ (each test folder has its own names).
function(orient_client_test name)
  add_executable(client_${name} ${name}.cc)
  target_link_libraries(client_${name} PRIVATE
    orient_client_testing Orient::cli Orient::client Orient::core Orient::testing
    GTest::gtest GTest::gmock GTest::gtest_main orient_warnings)
  # Each test starts its own orientd; bounded in time, no timing assertions.
  gtest_discover_tests(client_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180 LABELS client)
endfunction()

orient_client_test(cli_test)
orient_client_test(library_test)
orient_client_test(load_balancing_test)
orient_client_test(loss_test)
orient_client_test(csv_test)
orient_client_test(time_column_test)
# Records (docs/conventions.md §8) through the CLI: columns, headers, bad items, describe.
orient_client_test(record_cli_test)
# Derived items and mean resampling (docs/conventions.md §9) through the CLI.
orient_client_test(derive_cli_test)
# Detect (docs/conventions.md §10): the C++ client's call, and `orient detect` on real logs.
orient_client_test(detect_client_test)
orient_client_test(detect_cli_test)
orient_client_test(csv_columns_test)
