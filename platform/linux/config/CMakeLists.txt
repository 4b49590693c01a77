# ztrack_ecu_config: the ECU configuration file (JSON), the route planning shared by the
# ECU and the simulator, and the field-naming JSON readers (host code; both ztrack-ecu
# and ztrack-sim use it; it knows nothing of sim/).
find_package(nlohmann_json 3 REQUIRED)
add_library(ztrack_ecu_config STATIC
  src/json_fields.cpp
  src/sections.cpp
  src/route.cpp
  src/ecu_config.cpp)
target_include_directories(ztrack_ecu_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_ecu_config PUBLIC ztrack_core nlohmann_json::nlohmann_json)
ztrack_warnings(ztrack_ecu_config)
