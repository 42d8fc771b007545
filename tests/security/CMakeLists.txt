# Security tests (docs/reliability.md, "Security"): TLS, mutual TLS, bearer tokens and the start-up checks, against
# the real orientd and orient on loopback, with certificates made at test time by
# make_test_certs.sh (openssl). The Python client's side is tests/python/test_security.py.
find_package(gRPC CONFIG REQUIRED)

add_library(orient_security_testing STATIC test_certs.cc)
target_include_directories(orient_security_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(orient_security_testing PRIVATE
  ORIENT_MAKE_TEST_CERTS="${CMAKE_CURRENT_SOURCE_DIR}/make_test_certs.sh")
target_link_libraries(orient_security_testing
  PUBLIC orient_client_testing gRPC::grpc++ absl::strings absl::time
  PRIVATE orient_warnings)

function(orient_security_test name)
  add_executable(security_${name} ${name}.cc)
  target_link_libraries(security_${name} PRIVATE
    orient_security_testing orient_server_testing Orient::client GTest::gtest GTest::gmock
    GTest::gtest_main orient_warnings)
  gtest_discover_tests(security_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180
                       LABELS security)
endfunction()

orient_security_test(tls_test)
orient_security_test(token_test)
orient_security_test(startup_test)
orient_security_test(cli_security_test)

add_executable(security_lib_test security_lib_test.cc)
target_link_libraries(security_lib_test PRIVATE
  orient_server_lib GTest::gtest GTest::gmock GTest::gtest_main orient_warnings)
gtest_discover_tests(security_lib_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60
                     LABELS security)
