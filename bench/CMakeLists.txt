# Benchmarks: build/bin/orient_core_bench (Orient's batch API beside Eigen 3.4 and a plain
# single-purpose kernel). `make bench` runs them; `make test` runs each once on a tiny size.
find_package(benchmark REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(orient_bench_plain STATIC plain_kernels.cc)
target_include_directories(orient_bench_plain PUBLIC ${PROJECT_SOURCE_DIR})  # bench/plain_kernels.h
target_link_libraries(orient_bench_plain PRIVATE Orient::core_internal orient_warnings)
target_compile_options(orient_bench_plain PRIVATE -O3 -fno-math-errno -fno-trapping-math)

add_executable(orient_core_bench core_bench.cc)
target_link_libraries(orient_core_bench PRIVATE Orient::core_internal orient_bench_plain Eigen3::Eigen
                      benchmark::benchmark orient_warnings)

if(BUILD_TESTING)
  # Not a timing check: proves every benchmark still runs.
  add_test(NAME orient_core_bench_runs
           COMMAND orient_core_bench --benchmark_min_time=0.001 --benchmark_filter=.)
  # The scipy comparison (bench/scipy_compare.py), on a tiny batch: that it runs, no timing.
  add_test(NAME bench.scipy_compare_runs
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scipy_compare.py
                   --bench=$<TARGET_FILE:orient_core_bench> --samples=2000 --repeats=1
                   --min_time=0.001 --json)
endif()

# The service benchmark: orient_load drives orientd and the echo baselines (orient_echo with
# orientd's read-ahead and with a wider one).
if(TARGET orientd)
  add_executable(orient_echo echo_server.cc)
  # orient/server/malloc_tuning.h (header only)
  target_include_directories(orient_echo PRIVATE ${PROJECT_SOURCE_DIR}/server/include)
  target_link_libraries(orient_echo PRIVATE Orient::proto absl::flags absl::flags_parse
                        orient_warnings)
  add_executable(orient_load load.cc)
  target_include_directories(orient_load PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/server/include)
  target_link_libraries(orient_load PRIVATE Orient::proto absl::flags absl::flags_parse
                        absl::flags_usage absl::str_format absl::strings orient_warnings)
  target_compile_definitions(orient_load PRIVATE
    ORIENT_LOAD_ORIENTD="$<TARGET_FILE:orientd>" ORIENT_LOAD_ECHO="$<TARGET_FILE:orient_echo>")
  add_dependencies(orient_load orientd orient_echo)
  # The soak: bounded load with orientd's RSS over time (docs/reliability.md).
  add_executable(orient_soak soak.cc)
  target_include_directories(orient_soak PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/server/include)
  target_link_libraries(orient_soak PRIVATE Orient::proto absl::flags absl::flags_parse
                        absl::flags_usage absl::str_format absl::strings absl::synchronization
                        orient_warnings)
  target_compile_definitions(orient_soak PRIVATE ORIENT_SOAK_ORIENTD="$<TARGET_FILE:orientd>")
  add_dependencies(orient_soak orientd)
  if(BUILD_TESTING)
    # A short soak: no error, and RSS flat (within 64 MiB) after the warm-up; no timing check.
    # Under ASan freed memory waits in its quarantine (256 MiB by default) before reuse, so RSS
    # climbs by design there; the sanitizer build checks errors and leaks, not the RSS bound.
    set(_soak_rss_bound 64)
    if(ORIENT_SANITIZE)
      set(_soak_rss_bound 1024)
    endif()
    add_test(NAME orient_soak_short
             COMMAND orient_soak --seconds=20 --streams=8 --unary_clients=4 --check
                     --max_rss_growth_mib=${_soak_rss_bound})
    set_tests_properties(orient_soak_short PROPERTIES TIMEOUT 120 LABELS soak)
    # Not a timing check: proves the load tool and the echo baseline still run end to end.
    add_test(NAME orient_load_runs
             COMMAND orient_load --seconds=0.05 --batch=16 --streams=2 --json)
    # The same with the 10-value IMU record (docs/conventions.md §8) against the echo.
    add_test(NAME orient_load_imu_runs
             COMMAND orient_load --seconds=0.05 --batch=16 --streams=2 --record=imu --json)
    # The Python client against raw grpcio (bench/python_stream.py), briefly: that it runs.
    add_test(NAME bench.python_stream_runs
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_stream.py
                     --orientd=$<TARGET_FILE:orientd> --seconds=0.2 --rounds=1 --json)
    set_tests_properties(bench.python_stream_runs PROPERTIES
      ENVIRONMENT "ORIENT_PYTHON_DIR=${ORIENT_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1")
    # Unary Convert under h2load (bench/h2load_unary.py), a few thousand calls: that it runs.
    add_test(NAME bench.h2load_unary_runs
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/h2load_unary.py
                     --orientd=$<TARGET_FILE:orientd> --echo=$<TARGET_FILE:orient_echo>
                     --batch=1 --calls=2000 --rounds=1)
    set_tests_properties(bench.h2load_unary_runs PROPERTIES TIMEOUT 120
      ENVIRONMENT "ORIENT_PYTHON_DIR=${ORIENT_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1")
  endif()
endif()
