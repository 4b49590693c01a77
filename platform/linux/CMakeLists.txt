# Linux platform: SocketCAN backend, fixed-rate loop, ztrack-ecu.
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

# ztrack-ecu: the ECU process. Scenario loading and planning come from the simulator's
# library (ztrack_sim); the in-process vehicle of --no-can is sim/vehicle_can_node.cpp.
add_executable(ztrack-ecu ecu_main.cpp ${PROJECT_SOURCE_DIR}/sim/vehicle_can_node.cpp)
target_include_directories(ztrack-ecu PRIVATE ${PROJECT_SOURCE_DIR}/sim)
target_link_libraries(ztrack-ecu PRIVATE ztrack_platform_linux ztrack_sim ztrack_app_instances)
ztrack_warnings(ztrack-ecu)
