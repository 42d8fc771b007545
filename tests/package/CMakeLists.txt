# The Debian packages and orientd under systemd (docs/deploy.md, "Debian package and
# systemd"), run by Debian's /usr/bin/python3 with pytest:
#   test_package.py  builds the .debs with cpack into a temporary directory and checks their
#                    contents, dependencies and unit; as root, apt-get installs, runs and purges
#                    them (skipped, saying why, where it cannot)
#   test_systemd.py  readiness (sd_notify) against a NOTIFY_SOCKET the test listens on, the
#                    flags file and the unit's settings
set(ORIENT_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python that runs the pytest suite")
# An instrumented build (make test-sanitize, make fuzz) is no package: its binaries need the
# sanitizer runtime. Its orientd still speaks sd_notify.
set(_tests test_package test_systemd)
if(ORIENT_SANITIZE OR ORIENT_FUZZ)
  set(_tests test_systemd)
endif()
foreach(_name IN LISTS _tests)
  add_test(NAME package.${_name}
    COMMAND ${ORIENT_TEST_PYTHON} -m pytest -q -rs -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(package.${_name} PROPERTIES
    ENVIRONMENT "ORIENT_REPO=${PROJECT_SOURCE_DIR};ORIENT_BINARY_DIR=${CMAKE_BINARY_DIR};ORIENT_VERSION=${PROJECT_VERSION};ORIENTD=$<TARGET_FILE:orientd>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 900
    LABELS package)
endforeach()
# Installs from this build one at a time (each configures the unit into build/systemd/).
if(TEST package.test_package)
  set_tests_properties(package.test_package PROPERTIES RESOURCE_LOCK orient_install)
endif()
