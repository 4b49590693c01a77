ztrack_add_cpputest(test_ecu
  SOURCES test_supervisor.cpp test_actuator_limiter.cpp test_ecu_app.cpp test_ecu_closed_loop.cpp
  LIBS ztrack_hal ztrack_core
  LABELS ecu)

# The protocol/ECU headers compile without exceptions and RTTI.
add_library(ztrack_ecu_freestanding_check OBJECT freestanding_check.cpp)
target_link_libraries(ztrack_ecu_freestanding_check PRIVATE ztrack_hal ztrack_core)
target_compile_options(ztrack_ecu_freestanding_check PRIVATE -fno-exceptions -fno-rtti)
ztrack_warnings(ztrack_ecu_freestanding_check)

# Source rules (no OS/heap headers, no exceptions/RTTI, no std:: math) of the headers owned here,
# with the core's shared checker (tests/control/check_core_headers.cmake).
set(_zt_inc ${PROJECT_SOURCE_DIR}/core/include/ztrack)
set(_zt_protocol_headers
  ${_zt_inc}/can/crc8.hpp ${_zt_inc}/can/signal.hpp ${_zt_inc}/can/message_spec.hpp
  ${_zt_inc}/can/messages.hpp ${_zt_inc}/can/messages_generated.hpp ${_zt_inc}/can/rx_check.hpp
  ${_zt_inc}/ecu/supervisor.hpp ${_zt_inc}/ecu/actuator_limiter.hpp ${_zt_inc}/ecu/ecu_app.hpp
  ${PROJECT_SOURCE_DIR}/hal/include/ztrack/hal/loopback_bus.hpp)
add_test(NAME test_ecu_protocol_header_rules
  COMMAND ${CMAKE_COMMAND} "-DHEADERS=${_zt_protocol_headers}"
    -P ${PROJECT_SOURCE_DIR}/tests/control/check_core_headers.cmake)
set_tests_properties(test_ecu_protocol_header_rules PROPERTIES LABELS "unit;ecu")

# Cortex-M4F compile of the ECU step (hard float): no heap/OS symbols, float step free of soft-double.
find_program(ZTRACK_ARM_CXX arm-none-eabi-g++)
find_program(ZTRACK_ARM_NM arm-none-eabi-nm)
if(ZTRACK_ARM_CXX AND ZTRACK_ARM_NM AND NOT CMAKE_CROSSCOMPILING)
  get_target_property(_zt_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  add_test(NAME test_ecu_cortex_m4f_build
    COMMAND ${CMAKE_COMMAND} -DCXX=${ZTRACK_ARM_CXX} -DNM=${ZTRACK_ARM_NM}
      -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/freestanding_check.cpp
      "-DINC=${PROJECT_SOURCE_DIR}/core/include;${_zt_eigen_inc}"
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/ecu_cortex_m4f.o
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cortex_m_build.cmake)
  set_tests_properties(test_ecu_cortex_m4f_build PROPERTIES LABELS "unit;ecu;firmware" TIMEOUT 300)
endif()

# No heap use in the ECU step (plain executable: CppUTest's leak detector replaces operator new).
add_executable(test_ecu_no_alloc test_ecu_no_alloc.cpp)
target_link_libraries(test_ecu_no_alloc PRIVATE ztrack_hal ztrack_core)
ztrack_warnings(test_ecu_no_alloc)
add_test(NAME test_ecu_no_alloc COMMAND test_ecu_no_alloc)
set_tests_properties(test_ecu_no_alloc PROPERTIES LABELS "unit;ecu" TIMEOUT 60)
