# The sensor-log sample: a real PX4 flight log (data/, see data/SOURCES.md) streamed through
# orientd into ROS conventions. build/bin/orient_sensor_log.
add_executable(orient_sensor_log sensor_log.cc)
target_compile_definitions(orient_sensor_log
  PRIVATE ORIENT_EXAMPLE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(orient_sensor_log
  PRIVATE Orient::cli Orient::client Orient::core absl::flags absl::flags_parse
          absl::flags_usage absl::str_format orient_warnings)
