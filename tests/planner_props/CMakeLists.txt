# Planner property tests (random queries, RK4 cross-check, Dubins bound) and the
# ztrack-plan CLI test.
ztrack_add_cpputest(test_planner_props SOURCES test_cc_dubins_props.cpp LIBS ztrack_core
                    LABELS planner_props TIMEOUT 120)

if(TARGET ztrack-plan)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  ztrack_target_runner(zt_plan_exe ztrack-plan)  # through the emulator when cross-compiled
  add_test(NAME cli_ztrack_plan
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py ${zt_plan_exe})
  set_tests_properties(cli_ztrack_plan PROPERTIES LABELS cli TIMEOUT 120)
endif()
