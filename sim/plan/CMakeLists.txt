# ztrack-plan: host CLI over the CC-Dubins planner and CcTrajectory (JSON out).
find_package(nlohmann_json 3 REQUIRED)
add_executable(ztrack-plan main.cpp plan_cli.cpp)
target_link_libraries(ztrack-plan PRIVATE ztrack_core ztrack_cli nlohmann_json::nlohmann_json)
ztrack_warnings(ztrack-plan)
