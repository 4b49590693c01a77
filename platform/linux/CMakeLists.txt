# Linux platform: SocketCAN backend, fixed-rate loop, process helpers (ztrack_platform_linux);
# the command-line library (cli/), the ECU configuration and route planning (config/),
# the ECU application and its loop activity (ecu_program/), and ztrack-ecu. Nothing here
# includes or links sim/ (tests/arch checks it).
add_library(ztrack_platform_linux STATIC
  src/error_frame.cpp
  src/socket_can_bus.cpp
  src/linux_clock.cpp
  src/latency_histogram.cpp
  src/fixed_rate_loop.cpp
  src/process_cli.cpp)
add_library(ztrack::platform_linux ALIAS ztrack_platform_linux)
target_include_directories(ztrack_platform_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_platform_linux PUBLIC ztrack_hal)
ztrack_warnings(ztrack_platform_linux)

add_subdirectory(cli)
add_subdirectory(config)
add_subdirectory(ecu_program)

# ztrack-ecu: the composition root of the ECU process (main only wires).
add_executable(ztrack-ecu ecu_main.cpp)
target_link_libraries(ztrack-ecu PRIVATE ztrack_ecu_program ztrack_cli)
ztrack_warnings(ztrack-ecu)
