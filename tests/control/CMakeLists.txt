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
