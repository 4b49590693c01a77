# Planner property tests (random queries, RK4 cross-check, Dubins bound) and the
# ztrack-plan CLI test.
ztrack_add_cpputest(test_planner_props SOURCES test_cc_dubins_props.cpp LIBS ztrack_core
                    LABELS planner_props TIMEOUT 120)

if(TARGET ztrack-plan)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME cli_ztrack_plan
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py $<TARGET_FILE:ztrack-plan>)
  set_tests_properties(cli_ztrack_plan PROPERTIES LABELS cli TIMEOUT 120)
endif()
