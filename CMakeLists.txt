cmake_minimum_required(VERSION 3.25)
project(orient VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Warnings for our own targets only (not for generated code or dependencies).
add_library(orient_warnings INTERFACE)
# A switch over one of our enums that misses a value is an error, so adding a value (a sample
# error kind, a representation) cannot leave a table behind.
target_compile_options(orient_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror=switch)

# Sanitizer build (`make test-sanitize`, build dir build-sanitize): ASan + UBSan, with
# float-divide-by-zero and float-cast-overflow, every report fatal. It instruments everything
# this project compiles (core, generated protobuf code, server, clients, tests); Debian's
# gRPC, protobuf and Abseil stay uninstrumented, which ASan and UBSan tolerate.
# See docs/reliability.md.
# Fuzzing (`make fuzz`, build dir build-fuzz, clang only): the same sanitizers plus
# libFuzzer's coverage instrumentation; tests/fuzz links the fuzz targets with libFuzzer.
option(ORIENT_SANITIZE "Build with -fsanitize=address,undefined (docs/reliability.md)" OFF)
option(ORIENT_FUZZ "Build the fuzz targets with libFuzzer (clang; docs/reliability.md)" OFF)
if(ORIENT_SANITIZE OR ORIENT_FUZZ)
  set(_orient_sanitize_flags
    -fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${_orient_sanitize_flags})
  add_link_options(${_orient_sanitize_flags})
endif()
if(ORIENT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ORIENT_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(absl CONFIG REQUIRED)

include(CTest)

add_subdirectory(base)
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/proto/CMakeLists.txt)
  add_subdirectory(proto)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/client/CMakeLists.txt)
  add_subdirectory(client)
endif()
# cmake --install: programs, libraries, headers, the CMake and pkg-config packages, the Python
# package and the docs (cmake/install.cmake says where).
include(cmake/install.cmake)
# `make package`: the .deb packages (cmake/package.cmake).
include(cmake/package.cmake)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
