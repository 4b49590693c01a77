# A planted violation (tests/arch): platform/ linking the simulator library.
add_executable(planted planted_main.cpp ${PROJECT_SOURCE_DIR}/sim/vehicle_can_node.cpp)
target_link_libraries(planted PRIVATE ztrack_sim)
