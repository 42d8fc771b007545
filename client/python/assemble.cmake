# Assembles the orient Python package (run by CMakeLists.txt with cmake -P):
#   SOURCE_DIR  client/python/orient        the hand-written package
#   GEN_DIR     protoc's output              orient/v1/*_pb2*.py[i], health.desc
#   OUT_DIR     ${CMAKE_BINARY_DIR}/python/orient
# The generated modules import each other as `orient.v1.X`; here they move into the private
# subpackage `orient._proto` and their imports are rewritten to match.
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR}/_proto)

file(GLOB _py RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/*.py ${SOURCE_DIR}/py.typed
     ${SOURCE_DIR}/_proto/*.py)
foreach(_f IN LISTS _py)
  configure_file(${SOURCE_DIR}/${_f} ${OUT_DIR}/${_f} COPYONLY)
endforeach()

file(GLOB _generated ${GEN_DIR}/orient/v1/*.py ${GEN_DIR}/orient/v1/*.pyi)
foreach(_f IN LISTS _generated)
  get_filename_component(_name ${_f} NAME)
  file(READ ${_f} _text)
  string(REPLACE "from orient.v1 import " "from orient._proto import " _text "${_text}")
  file(WRITE ${OUT_DIR}/_proto/${_name} "${_text}")
endforeach()
configure_file(${GEN_DIR}/health.desc ${OUT_DIR}/_proto/health.desc COPYONLY)

# The packaging metadata, so that `pip install build/python` works.
get_filename_component(_root ${OUT_DIR} DIRECTORY)
configure_file(${SOURCE_DIR}/../pyproject.toml ${_root}/pyproject.toml COPYONLY)
configure_file(${SOURCE_DIR}/../README.md ${_root}/README.md COPYONLY)
