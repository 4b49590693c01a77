# CC-Reeds-Shepp planner tests: steering_functions' CC00-Reeds-Shepp answers for 500 queries
# (data/, copied from shared/oracles, see its README), seeded random queries (goal reached by an
# independent quadrature of the direction-aware model, limits, curvature continuity, zero
# curvature at cusps, never longer than CC-Dubins), float, and the API's error cases.
ztrack_add_cpputest(test_planner_rs SOURCES test_cc_reeds_shepp.cpp LIBS ztrack_core
                    LABELS planner_rs TIMEOUT 300)
target_compile_definitions(test_planner_rs PRIVATE
  ZTRACK_RS_ORACLE_TSV="${CMAKE_CURRENT_SOURCE_DIR}/data/cc00_reeds_shepp_oracle.tsv")
target_include_directories(test_planner_rs PRIVATE ${PROJECT_SOURCE_DIR}/tests/planner)

# No heap while planning (plain program with the shared allocation counter).
ztrack_add_no_alloc_test(test_planner_rs_no_alloc TARGET test_planner_rs_no_alloc SOURCE test_rs_no_alloc.cpp
  LIBS ztrack_core LABELS unit planner_rs PASS_FAIL_OUTPUT)
target_include_directories(test_planner_rs_no_alloc PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# Cortex-M4F compile of CcRsPlanner<float>: no heap, exceptions or double math.
get_target_property(_zt_rs_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
ztrack_add_cortex_m_compile_check(test_planner_rs_cortex_m4f_build SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m_rs.cpp
  OUT ${CMAKE_CURRENT_BINARY_DIR}/planner_rs_cortex_m4f.o
  INC ${PROJECT_SOURCE_DIR}/core/include SYS_INC ${_zt_rs_eigen_inc}
  FORBID_DOUBLE LABELS unit planner_rs firmware)

# Refusals and rare branches of the CC-Dubins and CC-Reeds-Shepp planners.
ztrack_add_cpputest(test_planner_cc_edges SOURCES test_cc_planner_edges.cpp LIBS ztrack_core LABELS planner_rs)
target_include_directories(test_planner_cc_edges PRIVATE ${PROJECT_SOURCE_DIR}/tests/planner)
