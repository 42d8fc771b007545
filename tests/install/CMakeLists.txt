# The installation as a user gets it: `cmake --install` into a temporary prefix, then an
# out-of-tree consumer built against it with find_package(Orient) and with pkg-config, each
# calling the installed orientd on a free loopback port (install_test.sh says what it checks).
# Not in an instrumented build (make test-sanitize, make fuzz): its libraries need the
# sanitizer runtime, so they are not what a consumer links.
if(ORIENT_SANITIZE OR ORIENT_FUZZ)
  return()
endif()
add_test(NAME install.consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install.consumer PROPERTIES TIMEOUT 600 LABELS install
                     RESOURCE_LOCK orient_install)
