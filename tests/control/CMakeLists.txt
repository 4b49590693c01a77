# Control core tests (issue 2): equations against finite differences, closed-loop
# tracking on the analytic references (double, float and Fixed), no heap in the loop, and a
# compile check of every core control/model/reference header with -fno-exceptions -fno-rtti.
ztrack_add_cpputest(test_control
  SOURCES test_point_control.cpp test_eps_point.cpp test_flat_states.cpp test_eps_trajectory.cpp
          test_bicycle_mapping.cpp test_tracker.cpp
  LIBS ztrack_core LABELS control)

# Closed loop (double, float and Fixed in separate executables to keep each translation unit small).
ztrack_add_cpputest(test_control_closed_loop SOURCES test_closed_loop.cpp
  LIBS ztrack_core LABELS control TIMEOUT 120)
ztrack_add_cpputest(test_control_closed_loop_float SOURCES test_closed_loop_float.cpp
  LIBS ztrack_core LABELS control TIMEOUT 120)
ztrack_add_cpputest(test_control_closed_loop_fixed SOURCES test_closed_loop_fixed.cpp
  LIBS ztrack_core LABELS control TIMEOUT 300)
# Reverse references (direction -1): mirror identity, continuous and 100 Hz loops, product
# controller with the plant in reverse gear.
ztrack_add_cpputest(test_control_reverse SOURCES test_closed_loop_reverse.cpp
  LIBS ztrack_core LABELS control TIMEOUT 120)

# No heap in the control loop: a plain program with the shared allocation counter.
ztrack_add_no_alloc_test(test_control_no_alloc TARGET test_control_no_alloc SOURCE test_no_alloc.cpp
  LIBS ztrack_core LABELS unit control PASS_FAIL_OUTPUT)

# Every control/model/reference header compiles with -fno-exceptions -fno-rtti.
ztrack_add_freestanding_check(ztrack_control_freestanding_check SOURCE freestanding_check.cpp
  LIBS ztrack_core)

# Source rules of the core headers owned here (no OS/heap headers, no std:: math).
set(_zt_core ${PROJECT_SOURCE_DIR}/core/include/ztrack)
set(_zt_owned_headers
  model/unicycle.hpp model/bicycle.hpp model/extended_dubins.hpp model/trailer.hpp model/rk4.hpp
  control/point_control.hpp control/eps_point.hpp control/bicycle_mapping.hpp
  control/flat_states.hpp control/eps_trajectory.hpp control/vehicle_state.hpp
  control/tracker_output.hpp control/eps_tracker.hpp reference/analytic.hpp)
list(TRANSFORM _zt_owned_headers PREPEND ${_zt_core}/)
ztrack_add_header_rules_test(test_control_core_header_rules HEADERS ${_zt_owned_headers}
  LABELS unit control)

# Refusals and rare branches of the eps tracker, point control, flat states and reference projection.
ztrack_add_cpputest(test_control_edges SOURCES test_control_edges.cpp LIBS ztrack_core LABELS control)
