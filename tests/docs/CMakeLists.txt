# docs/flags.md against the binaries just built: scripts/flags_reference.py --check regenerates
# the page from `orientd --helpfull` and `orient SUBCOMMAND --help` and fails, naming the flag,
# when the page has drifted (a flag missing or in no group, its type, default or help text
# changed). Fix: /usr/bin/python3 scripts/flags_reference.py --write, then review the diff.
if(NOT TARGET orientd OR NOT TARGET orient_cli)
  return()
endif()
set(ORIENT_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python that runs the pytest suite")
add_test(NAME docs.flags_reference
  COMMAND ${ORIENT_TEST_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/flags_reference.py --check
          --orientd=$<TARGET_FILE:orientd> --orient=$<TARGET_FILE:orient_cli>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.flags_reference PROPERTIES
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 120
  LABELS docs)

# The script itself: its --helpfull parser, and that --check fails naming the flag when the page
# drifts (a default, a help text, a row removed, the prose) or a new flag is in no group.
add_test(NAME docs.flags_reference_script
  COMMAND ${ORIENT_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_flags_reference.py -v
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(docs.flags_reference_script PROPERTIES
  ENVIRONMENT "ORIENTD=$<TARGET_FILE:orientd>;ORIENT_CLI=$<TARGET_FILE:orient_cli>;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 120
  LABELS docs)
