# ztrack_app_instances: the heavy core templates the host programs share, instantiated
# once (explicit instantiation definitions) instead of in every translation unit that
# uses them. Same rules as the core (std + Eigen only, no OS, no hal/); it is a compiled
# library only because an explicit instantiation needs one translation unit to live in.
# Host targets only: the firmware instantiates its own (64-segment, float) controller.
add_library(ztrack_app_instances STATIC tracking_controller_instances.cpp ecu_app_instances.cpp)
add_library(ztrack::app_instances ALIAS ztrack_app_instances)
target_include_directories(ztrack_app_instances PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_app_instances PUBLIC ztrack_core)
ztrack_warnings(ztrack_app_instances)
