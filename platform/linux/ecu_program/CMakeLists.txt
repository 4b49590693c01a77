# ztrack_ecu_program: the ECU application assembled from its configuration (EcuStack)
# and its activity in the fixed-rate loop (EcuTask). ztrack-ecu wires it to SocketCAN,
# ztrack-sim sitl to the in-memory loopback bus with the simulated vehicle.
add_library(ztrack_ecu_program STATIC
  src/ecu_stack.cpp
  src/ecu_task.cpp
  src/ecu_candump.cpp
  src/ecu_replay.cpp)
target_include_directories(ztrack_ecu_program PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_ecu_program PUBLIC ztrack_ecu_config ztrack_platform_linux ztrack_hal ztrack_app_instances)
ztrack_warnings(ztrack_ecu_program)
