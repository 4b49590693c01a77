ztrack_add_cpputest(test_ecu
  SOURCES test_supervisor.cpp test_actuator_limiter.cpp test_ecu_app.cpp test_ecu_closed_loop.cpp
    test_ecu_input_stage.cpp test_vehicle_node.cpp
  LIBS ztrack_hal ztrack_core
  LABELS ecu)

# Refusals and rare branches of the ECU step, the supervisor and the actuator limiter.
ztrack_add_cpputest(test_ecu_edges SOURCES test_ecu_edges.cpp LIBS ztrack_hal ztrack_core LABELS ecu)

# The protocol/ECU headers compile without exceptions and RTTI.
ztrack_add_freestanding_check(ztrack_ecu_freestanding_check SOURCE freestanding_check.cpp
  LIBS ztrack_hal ztrack_core)

# Source rules (no OS/heap headers, no exceptions/RTTI, no std:: math) of the headers owned here.
set(_zt_inc ${PROJECT_SOURCE_DIR}/core/include/ztrack)
ztrack_add_header_rules_test(test_ecu_protocol_header_rules
  HEADERS ${_zt_inc}/can/crc8.hpp ${_zt_inc}/can/signal.hpp ${_zt_inc}/can/message_spec.hpp
    ${_zt_inc}/can/messages.hpp ${_zt_inc}/can/messages_generated.hpp ${_zt_inc}/can/rx_check.hpp ${_zt_inc}/can/rx_table.hpp
    ${_zt_inc}/ecu/supervisor.hpp ${_zt_inc}/ecu/actuator_limiter.hpp ${_zt_inc}/ecu/ecu_app.hpp
    ${_zt_inc}/ecu/ecu_inputs.hpp ${_zt_inc}/ecu/pose_pairing.hpp ${_zt_inc}/ecu/dbc_enums.hpp
    ${_zt_inc}/ecu/command_encoder.hpp ${_zt_inc}/ecu/output_judge.hpp ${_zt_inc}/vehicle/vehicle_node.hpp
    ${PROJECT_SOURCE_DIR}/hal/include/ztrack/hal/loopback_bus.hpp
  LABELS unit ecu)

# Cortex-M4F compile of the ECU step (hard float): no heap/OS symbols, and the float
# instantiation alone (-DZT_FLOAT_ONLY) free of software double.
get_target_property(_zt_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
ztrack_add_cortex_m_compile_check(test_ecu_cortex_m4f_build SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/freestanding_check.cpp
  OUT ${CMAKE_CURRENT_BINARY_DIR}/ecu_cortex_m4f.o
  INC ${PROJECT_SOURCE_DIR}/core/include ${_zt_eigen_inc}
  FLOAT_ONLY_DEFINE ZT_FLOAT_ONLY LABELS unit ecu firmware)

# No heap use in the ECU step (plain program with the shared allocation counter).
ztrack_add_no_alloc_test(test_ecu_no_alloc TARGET test_ecu_no_alloc SOURCE test_ecu_no_alloc.cpp
  LIBS ztrack_hal ztrack_core LABELS unit ecu)

# The ECU's route channel (ecu/route_node.hpp, ecu/route_plan.hpp) in the closed loop with the
# vehicle node and the bicycle plant, with the real AES-128-CMAC (mbedTLS).
if(TARGET ztrack_platform_linux_secoc)
  ztrack_add_cpputest(test_route_ecu
    SOURCES test_route_node.cpp test_route_units.cpp
    LIBS ztrack_platform_linux_secoc ztrack_app_instances ztrack_hal ztrack_core
    LABELS ecu route)
endif()

# Refusals and rare branches of the route channel (ecu/route_node.hpp, ecu/route_plan.hpp).
if(TARGET ztrack_platform_linux_secoc)
  ztrack_add_cpputest(test_route_node_edges
    SOURCES test_route_node_edges.cpp
    LIBS ztrack_platform_linux_secoc ztrack_app_instances ztrack_hal ztrack_core
    LABELS ecu route)
endif()

# The routes section of the ECU configuration (platform/linux/config).
ztrack_add_cpputest(test_route_config SOURCES test_route_config.cpp LIBS ztrack_ecu_config LABELS ecu route)
target_compile_definitions(test_route_config PRIVATE ZTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET ztrack_platform_linux_secoc)
  ztrack_add_cpputest(test_route_join
    SOURCES test_route_join.cpp
    LIBS ztrack_platform_linux_secoc ztrack_app_instances ztrack_hal ztrack_core
    LABELS ecu route)
endif()

# The planning time of a 16-waypoint route (a figure, not a test; docs/routes.md).
add_executable(ztrack-route-plan-time route_plan_time.cpp)
target_link_libraries(ztrack-route-plan-time PRIVATE ztrack_core)
ztrack_warnings(ztrack-route-plan-time)
