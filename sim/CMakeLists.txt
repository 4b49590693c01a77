# Host simulator: library ztrack_sim (plant, scenario loader, closed loop, outputs) and
# the ztrack-sim executable (run | compare | sweep | vehicle).
find_package(nlohmann_json 3 REQUIRED)

add_library(ztrack_sim STATIC
  src/plant.cpp
  src/scenario.cpp
  src/reference_build.cpp
  src/run.cpp
  src/output.cpp)
target_include_directories(ztrack_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_sim PUBLIC ztrack_core ztrack_app_instances nlohmann_json::nlohmann_json)
target_compile_definitions(ztrack_sim PRIVATE ZTRACK_SIM_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plot")
ztrack_warnings(ztrack_sim)

# The CAN vehicle mode (firmware engineer): sim/vehicle_can.cpp defines
# ztrack_sim_vehicle_main; when it is present all sim/vehicle_can*.cpp are linked in,
# otherwise the weak fallback in src/vehicle_mode_fallback.cpp answers.
add_executable(ztrack-sim src/main.cpp src/vehicle_mode_fallback.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vehicle_can.cpp)
  file(GLOB ZTRACK_SIM_VEHICLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vehicle_can*.cpp)
  target_sources(ztrack-sim PRIVATE ${ZTRACK_SIM_VEHICLE_SOURCES})
  foreach(lib ztrack_hal ztrack_platform_linux)
    if(TARGET ${lib})
      target_link_libraries(ztrack-sim PRIVATE ${lib})
    endif()
  endforeach()
endif()
target_link_libraries(ztrack-sim PRIVATE ztrack_sim)
ztrack_warnings(ztrack-sim)

# ztrack-plan and its tools (trajectory engineer).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plan/CMakeLists.txt)
  add_subdirectory(plan)
endif()
