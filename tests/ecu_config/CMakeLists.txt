# The ECU configuration file and the shared route planning (platform/linux/config).
ztrack_add_cpputest(test_ecu_config SOURCES test_ecu_config.cpp LIBS ztrack_ecu_config LABELS unit platform TIMEOUT 60)
target_compile_definitions(test_ecu_config PRIVATE ZTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Invalid ECU configuration files through ztrack-ecu: exit 2, the message names the field.
ztrack_target_runner(zt_ecu_exe3 ztrack-ecu)
foreach(case IN ITEMS "missing_route|ecu-config: route is missing" "speed_zero|ecu-config: route.speed_m_s must be > 0"
                      "rate_string|ecu-config: rates.control_hz must be a number")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 expect)
  add_test(NAME ecu_config.cli.invalid.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=${zt_ecu_exe3}
      "-DARGS=--config;${CMAKE_CURRENT_SOURCE_DIR}/invalid/${name}.json;--can;vcan0" -DRC=2 "-DEXPECT=${expect}"
      -P ${PROJECT_SOURCE_DIR}/tests/sim/cli_expect.cmake)
  set_tests_properties(ecu_config.cli.invalid.${name} PROPERTIES LABELS "cli;platform" TIMEOUT 60)
endforeach()
