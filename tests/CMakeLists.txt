find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(testing)
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt AND TARGET orient_server_lib)
  add_subdirectory(server)
endif()
