# Orient::proto — the wire contract (package orient.v1), compiled to C++ at build time.
# The generated *.pb.* and *.grpc.pb.* files live in the build tree only, never in git.
# Server, clients and tests link this one target.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

# The .proto files, relative to this folder (their import root). Other generators (the Python
# stubs) may reuse these two variables.
set(ORIENT_PROTO_ROOT ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "import root of orient.v1")
set(ORIENT_PROTO_FILES
  orient/v1/spec.proto
  orient/v1/convert.proto
  orient/v1/describe.proto
  orient/v1/orient_service.proto
  CACHE INTERNAL "the orient.v1 .proto files, relative to ORIENT_PROTO_ROOT")

set(_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_srcs)
set(_hdrs)
set(_abs_protos)
foreach(_proto IN LISTS ORIENT_PROTO_FILES)
  list(APPEND _abs_protos ${ORIENT_PROTO_ROOT}/${_proto})
endforeach()

foreach(_proto IN LISTS ORIENT_PROTO_FILES)
  string(REGEX REPLACE "\\.proto$" "" _stem ${_proto})
  set(_out
    ${_gen_dir}/${_stem}.pb.cc ${_gen_dir}/${_stem}.pb.h
    ${_gen_dir}/${_stem}.grpc.pb.cc ${_gen_dir}/${_stem}.grpc.pb.h)
  add_custom_command(
    OUTPUT ${_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen_dir}
    COMMAND protobuf::protoc
      --proto_path=${ORIENT_PROTO_ROOT}
      --cpp_out=${_gen_dir}
      --grpc_out=${_gen_dir}
      --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
      ${ORIENT_PROTO_ROOT}/${_proto}
    # Any file may import any other: regenerate when one changes.
    DEPENDS ${_abs_protos} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${_proto}"
    VERBATIM)
  list(APPEND _srcs ${_gen_dir}/${_stem}.pb.cc ${_gen_dir}/${_stem}.grpc.pb.cc)
  list(APPEND _hdrs ${_gen_dir}/${_stem}.pb.h ${_gen_dir}/${_stem}.grpc.pb.h)
endforeach()

add_library(orient_proto ${_srcs} ${_hdrs})
add_library(Orient::proto ALIAS orient_proto)
# #include "orient/v1/convert.pb.h"
target_include_directories(orient_proto SYSTEM PUBLIC ${_gen_dir})
target_link_libraries(orient_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
