# Hardware abstraction layer: interfaces only (CAN bus, monotonic clock).
add_library(ztrack_hal INTERFACE)
add_library(ztrack::hal ALIAS ztrack_hal)
target_include_directories(ztrack_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_hal INTERFACE ztrack_core)
