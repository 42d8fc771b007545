# An out-of-tree consumer of an installed Orient (tests/install/install_test.sh): nothing of
# the Orient tree, only find_package. Its own flags are the only ones it compiles with.
cmake_minimum_required(VERSION 3.16)
project(orient_consumer LANGUAGES CXX)
find_package(Orient 0.1 CONFIG REQUIRED COMPONENTS core client)
add_executable(orient_consumer consumer.cc)
target_link_libraries(orient_consumer PRIVATE Orient::core Orient::client)
