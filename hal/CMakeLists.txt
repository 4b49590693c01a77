# Hardware abstraction layer: interfaces (CAN bus, monotonic clock), the in-memory
# loopback CAN bus (header-only) and the protocol's DBC (hal/dbc/ztrack.dbc).
add_library(ztrack_hal INTERFACE)
add_library(ztrack::hal ALIAS ztrack_hal)
target_include_directories(ztrack_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ztrack_hal INTERFACE ztrack_core)

# The DBC is the single source of the frame layout; the core's tables are generated
# from it and committed. Regenerate with: cmake --build <dir> --target ztrack_gen_can_tables
set(ZTRACK_DBC ${CMAKE_CURRENT_SOURCE_DIR}/dbc/ztrack.dbc CACHE INTERNAL "ztrack protocol DBC")
if(NOT CMAKE_CROSSCOMPILING)
  find_program(ZTRACK_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT ZTRACK_PYTHON3)
    find_program(ZTRACK_PYTHON3 NAMES python3)
  endif()
  add_custom_target(ztrack_gen_can_tables
    COMMAND ${ZTRACK_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/dbc/gen_tables.py ${ZTRACK_DBC}
            ${PROJECT_SOURCE_DIR}/core/include/ztrack/can/messages_generated.hpp
    COMMENT "Generating core/include/ztrack/can/messages_generated.hpp from ztrack.dbc"
    VERBATIM)
endif()
