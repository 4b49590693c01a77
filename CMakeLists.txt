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
option(ZTRACK_VCAN_TESTS "Register the SocketCAN tests that run inside a QEMU VM (label vcan)" OFF)

if(ZTRACK_COVERAGE)
  add_compile_options(--coverage -fprofile-update=atomic)
  add_link_options(--coverage)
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
