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
  src/process_cli.cpp
  src/candump_log.cpp
  src/isotp_socket.cpp
  src/isotp_open.cpp)
add_library(ztrack::platform_linux ALIAS ztrack_platform_linux)
target_include_directories(ztrack_platform_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_platform_linux PUBLIC ztrack_hal)
ztrack_warnings(ztrack_platform_linux)

# Route security backends (docs/protocol.md "Routes"): AES-128-CMAC with mbedTLS behind
# hal::MessageAuthenticator, and the file-backed freshness counter behind hal::CounterStore.
# Only when mbedTLS (Debian libmbedtls-dev) is found for the target.
find_path(ZTRACK_MBEDTLS_INCLUDE mbedtls/cmac.h)
find_library(ZTRACK_MBEDCRYPTO mbedcrypto)
if(ZTRACK_MBEDTLS_INCLUDE AND ZTRACK_MBEDCRYPTO)
  add_library(ztrack_platform_linux_secoc STATIC src/mbedtls_cmac_authenticator.cpp src/file_counter_store.cpp)
  target_include_directories(ztrack_platform_linux_secoc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(ztrack_platform_linux_secoc SYSTEM PRIVATE ${ZTRACK_MBEDTLS_INCLUDE})
  target_link_libraries(ztrack_platform_linux_secoc PUBLIC ztrack_hal PRIVATE ${ZTRACK_MBEDCRYPTO})
  ztrack_warnings(ztrack_platform_linux_secoc)
else()
  message(STATUS "mbedTLS not found: ztrack_platform_linux_secoc (route CMAC) not built")
endif()

add_subdirectory(cli)
add_subdirectory(config)
add_subdirectory(ecu_program)

# ztrack-ecu: the composition root of the ECU process (main only wires).
add_executable(ztrack-ecu ecu_main.cpp)
target_link_libraries(ztrack-ecu PRIVATE ztrack_ecu_program ztrack_cli)
ztrack_warnings(ztrack-ecu)

# ztrack-replay: an ECU candump log back through the ECU step, offline (docs/replay.md).
add_executable(ztrack-replay replay_main.cpp)
target_link_libraries(ztrack-replay PRIVATE ztrack_ecu_program ztrack_cli)
ztrack_warnings(ztrack-replay)

# ztrack-route: the planner's route upload over ISO-TP (route_tool/, docs/routes-tool.md).
if(TARGET ztrack_platform_linux_secoc)
  add_subdirectory(route_tool)
  add_executable(ztrack-route route_main.cpp)
  target_link_libraries(ztrack-route PRIVATE ztrack_route_tool ztrack_cli)
  ztrack_warnings(ztrack-route)
endif()
