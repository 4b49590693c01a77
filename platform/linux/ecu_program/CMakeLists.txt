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
# Routes over CAN (EcuRoutes: CAN_ISOTP socket, route channel, planning thread) where the
# mbedTLS CMAC backend exists; ZTRACK_HAVE_ROUTES tells ztrack-ecu.
if(TARGET ztrack_platform_linux_secoc)
  target_sources(ztrack_ecu_program PRIVATE src/ecu_routes.cpp)
  target_link_libraries(ztrack_ecu_program PUBLIC ztrack_platform_linux_secoc)
  target_compile_definitions(ztrack_ecu_program PUBLIC ZTRACK_HAVE_ROUTES=1)
  find_package(Threads REQUIRED)
  target_link_libraries(ztrack_ecu_program PUBLIC Threads::Threads)
endif()
