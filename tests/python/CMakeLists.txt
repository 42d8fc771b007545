# The pytest suite of the orient Python package, under ctest: one ctest entry per test file,
# each run by Debian's /usr/bin/python3 (the python3 first on PATH may not see Debian's
# grpcio, protobuf and numpy) with the package assembled in ${ORIENT_PYTHON_DIR}. A fixture
# starts the real orientd on a free loopback port.
set(ORIENT_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python that runs the pytest suite")
file(GLOB _tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(_test IN LISTS _tests)
  get_filename_component(_name ${_test} NAME_WE)
  add_test(NAME python.${_name}
    COMMAND ${ORIENT_TEST_PYTHON} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/${_test}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${_name} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${ORIENT_PYTHON_DIR};ORIENTD=$<TARGET_FILE:orientd>;ORIENT_EXAMPLES=${PROJECT_SOURCE_DIR}/client/python/examples;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg"
    TIMEOUT 300
    LABELS python)
endforeach()
