# ztrack - zero-error eps-trajectory tracking controller firmware core.
cmake_minimum_required(VERSION 3.25)
project(ztrack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ZtrackWarnings)
include(ZtrackEmulator)  # ztrack_target_runner(): scripts run cross-built programs through the emulator

# What to build. The Cortex-M firmware build turns the host-only parts off.
option(ZTRACK_BUILD_TESTS "Build the CppUTest unit tests" ON)
option(ZTRACK_BUILD_HOST_TOOLS "Build host programs (simulator, planner CLI, Linux ECU)" ON)
option(ZTRACK_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" OFF)
option(ZTRACK_COVERAGE "Instrument project code for gcov/gcovr" OFF)
option(ZTRACK_FUZZ "Build the libFuzzer fuzzers of tests/fuzz (clang; every target with ASan + UBSan and fuzzer coverage)" OFF)
option(ZTRACK_VCAN_TESTS "Register the SocketCAN tests that run inside a QEMU VM (label vcan)" OFF)

# How gcov updates its counters: atomic (thread-safe, the default) or single (plain increments,
# about 20x faster in the Eigen-heavy closed-loop tests; host-asan uses it: no host test starts
# a thread, and a lost increment could only change a count, not whether a line ran).
set(ZTRACK_COVERAGE_UPDATE atomic CACHE STRING "gcov counter update mode (-fprofile-update): atomic or single")
if(ZTRACK_COVERAGE)
  add_compile_options(--coverage -fprofile-update=${ZTRACK_COVERAGE_UPDATE})
  add_link_options(--coverage)
endif()

if(ZTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ZTRACK_FUZZ needs clang (libFuzzer): configure with preset host-fuzz")
  endif()
  # Every project target is instrumented (coverage feedback reaches the libraries); the fuzzers
  # themselves link -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  # clang reports every double literal handed to c<S>(long double) (math/scalar.hpp) as a
  # promotion; GCC, the project compiler, keeps the warning.
  list(APPEND ZTRACK_WARNING_FLAGS -Wno-double-promotion)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(core)
add_subdirectory(hal)
if(ZTRACK_BUILD_HOST_TOOLS)
  add_subdirectory(platform/linux)
  add_subdirectory(sim)
endif()
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  enable_testing()  # the firmware's own tests (run in QEMU), no CppUTest there
  if(ZTRACK_FW_BOARD STREQUAL "mps2-an385")
    add_subdirectory(platform/cortex-m/m3)  # Cortex-M3, fixed point (toolchain/arm-none-eabi-cortex-m3.cmake)
  else()
    add_subdirectory(platform/cortex-m)
  endif()
endif()

if(ZTRACK_BUILD_TESTS)
  enable_testing()
  include(CppUTest)
  add_subdirectory(tests)
endif()
