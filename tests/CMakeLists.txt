find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(testing)
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt AND TARGET orient_server_lib)
  add_subdirectory(server)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/client/CMakeLists.txt AND TARGET orient_cli AND TARGET orientd)
  add_subdirectory(client)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/security/CMakeLists.txt AND TARGET orient_server_testing AND TARGET orient_client_testing)
  add_subdirectory(security)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt AND TARGET orient_python AND TARGET orientd)
  add_subdirectory(python)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reflection/CMakeLists.txt AND TARGET orientd)
  add_subdirectory(reflection)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/deploy/CMakeLists.txt AND TARGET orientd AND TARGET orient_cli AND TARGET orient_python)
  add_subdirectory(deploy)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/install/CMakeLists.txt AND TARGET orientd AND TARGET orient_client)
  add_subdirectory(install)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/docs/CMakeLists.txt AND TARGET orientd AND TARGET orient_cli)
  add_subdirectory(docs)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()

# Every C++ file of ours as .clang-format says, by clang-format 14 (scripts/check-format.sh;
# `make format` fixes them).
add_test(NAME format.check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format.check PROPERTIES TIMEOUT 300 LABELS format)

# No function in base/, core/, server/ or client/ over 100 lines (clang-tidy 14 over this
# build's compile_commands.json; scripts/check-function-size.sh).
add_test(NAME lint.function_size
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-function-size.sh ${CMAKE_BINARY_DIR})
set_tests_properties(lint.function_size PROPERTIES TIMEOUT 600 LABELS lint)
