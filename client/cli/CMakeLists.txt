# Orient::cli — the `orient` subcommands (headers include/orient/cli/), and the `orient` binary
# (build/bin/orient), a thin src/main.cc over them.
add_library(orient_cli_lib
  src/convert_command.cc
  src/csv.cc
  src/csv_columns.cc
  src/detect_command.cc
  src/detect_output.cc
  src/time_column.cc
  src/info_commands.cc
)
add_library(Orient::cli ALIAS orient_cli_lib)
target_include_directories(orient_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(orient_cli_lib
  PUBLIC Orient::client Orient::base absl::status absl::strings absl::span
  PRIVATE absl::str_format absl::synchronization absl::time orient_warnings)

add_executable(orient_cli src/main.cc)
set_target_properties(orient_cli PROPERTIES OUTPUT_NAME orient)
target_link_libraries(orient_cli
  PRIVATE Orient::cli Orient::base absl::flags absl::flags_parse absl::flags_usage orient_warnings)
