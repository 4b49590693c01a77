# Control core tests (issue 2): equations against finite differences, closed-loop
# tracking on the analytic references (double and float), no heap in the loop, and a
# compile check of every core control/model/reference header with -fno-exceptions -fno-rtti.
ztrack_add_cpputest(test_control
  SOURCES test_point_control.cpp test_eps_point.cpp test_flat_states.cpp test_eps_trajectory.cpp
          test_bicycle_mapping.cpp
  LIBS ztrack_core LABELS control)
