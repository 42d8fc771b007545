# Static checks of docker/ and deploy/k8s/ (no Docker engine or cluster needed), run by Debian's
# /usr/bin/python3 with pytest and python3-yaml. They run the real orientd and orient built here
# with the flags the Dockerfile, compose file and Deployment pass.
set(ORIENT_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python that runs the pytest suite")
add_test(NAME deploy.test_deploy
  COMMAND ${ORIENT_TEST_PYTHON} -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_deploy.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set(_env
  "ORIENT_REPO=${PROJECT_SOURCE_DIR}"
  "ORIENT_BINARY_DIR=${CMAKE_BINARY_DIR}"
  "ORIENTD=$<TARGET_FILE:orientd>"
  "ORIENT_CLI=$<TARGET_FILE:orient_cli>"
  "PYTHONDONTWRITEBYTECODE=1")
if(ORIENT_PYTHON_DIR)
  list(APPEND _env "PYTHONPATH=${ORIENT_PYTHON_DIR}")
endif()
set_tests_properties(deploy.test_deploy PROPERTIES
  ENVIRONMENT "${_env}"
  TIMEOUT 300
  LABELS deploy)
