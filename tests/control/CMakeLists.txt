# Control core tests (issue 2): equations against finite differences, closed-loop
# tracking on the analytic references (double and float), no heap in the loop, and a
# compile check of every core control/model/reference header with -fno-exceptions -fno-rtti.
ztrack_add_cpputest(test_control
  SOURCES test_point_control.cpp test_eps_point.cpp test_flat_states.cpp test_eps_trajectory.cpp
          test_bicycle_mapping.cpp test_tracker.cpp
  LIBS ztrack_core LABELS control)

# Closed loop (double and float in separate executables to keep each translation unit small).
ztrack_add_cpputest(test_control_closed_loop SOURCES test_closed_loop.cpp
  LIBS ztrack_core LABELS control TIMEOUT 120)
ztrack_add_cpputest(test_control_closed_loop_float SOURCES test_closed_loop_float.cpp
  LIBS ztrack_core LABELS control TIMEOUT 120)

# No heap in the control loop: a plain program (it replaces operator new and malloc, which
# CppUTest's leak detector also does), registered directly with CTest.
add_executable(test_control_no_alloc test_no_alloc.cpp)
target_link_libraries(test_control_no_alloc PRIVATE ztrack_core)
ztrack_warnings(test_control_no_alloc)
add_test(NAME test_control_no_alloc COMMAND test_control_no_alloc)
set_tests_properties(test_control_no_alloc PROPERTIES LABELS "unit;control" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")

# Every control/model/reference header compiles with -fno-exceptions -fno-rtti.
add_library(ztrack_control_freestanding_check OBJECT freestanding_check.cpp)
target_link_libraries(ztrack_control_freestanding_check PRIVATE ztrack_core)
target_compile_options(ztrack_control_freestanding_check PRIVATE -fno-exceptions -fno-rtti)
ztrack_warnings(ztrack_control_freestanding_check)

# Source rules of the core headers owned here (no OS/heap headers, no std:: math).
set(_zt_core ${CMAKE_CURRENT_SOURCE_DIR}/../../core/include/ztrack)
set(_zt_owned_headers
  model/unicycle.hpp model/bicycle.hpp model/extended_dubins.hpp model/trailer.hpp model/rk4.hpp
  control/point_control.hpp control/eps_point.hpp control/bicycle_mapping.hpp
  control/flat_states.hpp control/eps_trajectory.hpp control/vehicle_state.hpp
  control/tracker_output.hpp control/eps_tracker.hpp reference/analytic.hpp)
list(TRANSFORM _zt_owned_headers PREPEND ${_zt_core}/)
add_test(NAME test_control_core_header_rules
  COMMAND ${CMAKE_COMMAND} "-DHEADERS=${_zt_owned_headers}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_headers.cmake)
set_tests_properties(test_control_core_header_rules PROPERTIES LABELS "unit;control")
