# Host simulator: library ztrack_sim (plant, scenario loader, closed loop, outputs, the
# ECU configuration of a scenario), the simulated vehicle as a CAN node (ztrack_sim_can),
# and the ztrack-sim executable (run | compare | sweep | vehicle | sitl | ecu-config).
# sim/ may use platform/ (the ECU configuration, SocketCAN, the ECU program); never the
# other way round.
add_library(ztrack_sim STATIC
  src/plant.cpp
  src/scenario.cpp
  src/reference_build.cpp
  src/ecu_config_from_scenario.cpp
  src/run.cpp
  src/output.cpp
  src/identify.cpp)
target_include_directories(ztrack_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_sim PUBLIC ztrack_core ztrack_app_instances ztrack_ecu_config)
target_compile_definitions(ztrack_sim PRIVATE ZTRACK_SIM_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plot")
ztrack_warnings(ztrack_sim)

# The simulated vehicle as a CAN node on any hal::CanBus.
add_library(ztrack_sim_can STATIC vehicle_can_node.cpp)
target_include_directories(ztrack_sim_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ztrack_sim_can PUBLIC ztrack_sim ztrack_hal)
ztrack_warnings(ztrack_sim_can)

add_executable(ztrack-sim src/main.cpp src/cmd_ecu_config.cpp src/cmd_identify.cpp vehicle_can.cpp sitl.cpp)
target_link_libraries(ztrack-sim PRIVATE ztrack_sim ztrack_sim_can ztrack_ecu_program ztrack_platform_linux ztrack_cli)
ztrack_warnings(ztrack-sim)

# ztrack-plan and its tools.
add_subdirectory(plan)
