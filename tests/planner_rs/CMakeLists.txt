# CC-Reeds-Shepp planner tests: steering_functions' CC00-Reeds-Shepp answers for 500 queries
# (data/, copied from shared/oracles, see its README), seeded random queries (goal reached by an
# independent quadrature of the direction-aware model, limits, curvature continuity, zero
# curvature at cusps, never longer than CC-Dubins), float, and the API's error cases.
ztrack_add_cpputest(test_planner_rs SOURCES test_cc_reeds_shepp.cpp LIBS ztrack_core
                    LABELS planner_rs TIMEOUT 300)
target_compile_definitions(test_planner_rs PRIVATE
  ZTRACK_RS_ORACLE_TSV="${CMAKE_CURRENT_SOURCE_DIR}/data/cc00_reeds_shepp_oracle.tsv")
target_include_directories(test_planner_rs PRIVATE ${PROJECT_SOURCE_DIR}/tests/planner)
