# Integration tests of orientd: a harness starts the real binary on a free loopback port.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

add_library(orient_server_testing STATIC corrupting_proxy.cc orientd_process.cc test_util.cc)
target_include_directories(orient_server_testing PUBLIC ${PROJECT_SOURCE_DIR})
# The binary under test, by path; built before the tests.
target_compile_definitions(orient_server_testing PRIVATE ORIENTD_PATH="$<TARGET_FILE:orientd>")
add_dependencies(orient_server_testing orientd)
target_link_libraries(orient_server_testing
  PUBLIC Orient::core Orient::proto gRPC::grpc++ GTest::gtest GTest::gmock
         absl::status absl::statusor absl::strings absl::synchronization absl::time
  PRIVATE orient_warnings)

# Targets are prefixed server_ (tests/core has its own convert_test).
function(orient_server_test name)
  add_executable(server_${name} ${name}.cc)
  target_link_libraries(server_${name} PRIVATE
    orient_server_testing GTest::gtest_main orient_warnings)
  # Each test starts its own orientd; bounded in time (no timing assertions).
  gtest_discover_tests(server_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180 LABELS server)
endfunction()

orient_server_test(convert_test)
orient_server_test(convert_stream_test)
orient_server_test(describe_test)
orient_server_test(health_test)
orient_server_test(shutdown_test)
orient_server_test(stream_options_test)
# The bad-input and fault matrix (docs/reliability.md); it drives our C++ client too.
orient_server_test(fault_matrix_test)
target_link_libraries(server_fault_matrix_test PRIVATE Orient::client)
# Limits that need a server of their own: descriptors exhausted (CVE-2023-4785), slow consumer.
orient_server_test(limits_test)
target_link_libraries(server_limits_test PRIVATE Orient::client)
target_compile_definitions(server_stream_options_test PRIVATE
  ORIENT_TEST_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/client/examples/data")

# The server library's pieces, without a running server.
add_executable(server_lib_test server_lib_test.cc)
target_link_libraries(server_lib_test PRIVATE
  orient_server_lib orient_server_testing GTest::gtest_main orient_warnings)
gtest_discover_tests(server_lib_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS server)

# The stream protocol without gRPC (orient/server/stream_session.h).
add_executable(server_stream_session_test stream_session_test.cc)
target_link_libraries(server_stream_session_test PRIVATE
  orient_server_lib GTest::gtest GTest::gmock GTest::gtest_main orient_warnings)
gtest_discover_tests(server_stream_session_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60
                     LABELS server)

# orient/server/limits.h, orient/server/listener_watch.h and the registry's limit, without a running server.
add_executable(limits_lib_test limits_lib_test.cc)
target_link_libraries(limits_lib_test PRIVATE orient_server_lib GTest::gtest_main orient_warnings)
gtest_discover_tests(limits_lib_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS server)
# orient/server/systemd_notify.h against a socket of the test's own.
add_executable(server_systemd_notify_test systemd_notify_test.cc)
target_link_libraries(server_systemd_notify_test PRIVATE
  orient_server_lib GTest::gtest GTest::gtest_main orient_warnings)
gtest_discover_tests(server_systemd_notify_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60
                     LABELS server)
# The logs and the metrics alone (the metrics test reads the registry through prometheus-cpp).
find_package(prometheus-cpp CONFIG REQUIRED)
foreach(_unit log_test metrics_test)
  add_executable(server_${_unit} ${_unit}.cc)
  target_link_libraries(server_${_unit} PRIVATE
    orient_server_lib prometheus-cpp::core GTest::gtest GTest::gmock GTest::gtest_main
    orient_warnings)
  gtest_discover_tests(server_${_unit} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 LABELS server)
endforeach()
# Records (docs/conventions.md §8) against Eigen, and the real PX4 log of client/examples/data.
orient_server_test(record_test)
target_link_libraries(server_record_test PRIVATE Orient::testing)
target_compile_definitions(server_record_test PRIVATE
  ORIENT_TEST_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/client/examples/data")
# Derived angular velocity and mean resampling (docs/conventions.md §9) over the wire, with two
# real flights (client/examples/data, tests/data).
orient_server_test(derive_stream_test)
# Detect (docs/conventions.md §10): a real flight in many requests, malformed requests, limits.
orient_server_test(detect_test)
target_compile_definitions(server_detect_test PRIVATE
  ORIENT_TEST_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/client/examples/data"
  ORIENT_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(server_derive_stream_test PRIVATE Orient::testing)
target_compile_definitions(server_derive_stream_test PRIVATE
  ORIENT_TEST_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/client/examples/data"
  ORIENT_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
