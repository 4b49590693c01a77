# Benchmarks (Google Benchmark), only with ZTRACK_BUILD_BENCHMARKS (host-release turns it on).
# Run them with scripts/bench. Not registered with CTest: timings are not pass/fail.
if(ZTRACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(ztrack_bench bench_planner.cpp bench_actuator.cpp)
  target_link_libraries(ztrack_bench PRIVATE ztrack_core benchmark::benchmark)
  target_include_directories(ztrack_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  ztrack_warnings(ztrack_bench)
endif()
