ztrack_add_cpputest(test_trajectory SOURCES test_cc_trajectory.cpp LIBS ztrack_core LABELS trajectory)
ztrack_add_cpputest(test_speed_profile SOURCES test_speed_profile.cpp LIBS ztrack_core
                    LABELS trajectory TIMEOUT 120)
ztrack_add_cpputest(test_trajectory_closed_loop SOURCES test_closed_loop.cpp LIBS ztrack_core
                    LABELS trajectory closed_loop TIMEOUT 120)

# No heap while planning, building and evaluating: a plain program with the shared
# allocation counter.
ztrack_add_no_alloc_test(test_trajectory_no_alloc TARGET test_trajectory_no_alloc
  SOURCE test_no_alloc.cpp LIBS ztrack_core LABELS unit trajectory PASS_FAIL_OUTPUT)

# The trajectory headers compile with -fno-exceptions -fno-rtti (explicit instantiations).
ztrack_add_freestanding_check(ztrack_trajectory_freestanding_check SOURCE freestanding_check.cpp
  LIBS ztrack_core)

# Source rules of the core headers owned here.
ztrack_add_header_rules_test(test_trajectory_core_header_rules
  HEADERS ${PROJECT_SOURCE_DIR}/core/include/ztrack/trajectory/cc_trajectory.hpp
          ${PROJECT_SOURCE_DIR}/core/include/ztrack/trajectory/trajectory_sample.hpp
          ${PROJECT_SOURCE_DIR}/core/include/ztrack/trajectory/speed_profile.hpp
  LABELS unit trajectory)

ztrack_add_cpputest(test_trajectory_random_paths SOURCES test_random_paths.cpp LIBS ztrack_core
                    LABELS trajectory TIMEOUT 120)

# Paths with both directions of travel: stops at cusps, reverse derivatives (docs/reverse-and-cusps.md).
ztrack_add_cpputest(test_trajectory_cusps SOURCES test_cusps.cpp LIBS ztrack_core LABELS trajectory TIMEOUT 120)
ztrack_add_cpputest(test_trajectory_cusps_closed_loop SOURCES test_cusps_closed_loop.cpp LIBS ztrack_core
                    LABELS trajectory closed_loop TIMEOUT 120)

# Refusals and rare branches of the speed profile and the CC trajectory.
ztrack_add_cpputest(test_trajectory_edges SOURCES test_trajectory_edges.cpp LIBS ztrack_core LABELS trajectory)
