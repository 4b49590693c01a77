# Host build of the firmware's paper loop (platform/cortex-m/include/ztrack_fw/paper_loop.hpp):
# unit tests of the figures the Cortex-M4F image must reproduce, and ztrack-fw-paper-host,
# the program printing them in the firmware's format.
add_library(ztrack_fw_headers INTERFACE)
target_include_directories(ztrack_fw_headers INTERFACE ${PROJECT_SOURCE_DIR}/platform/cortex-m/include)
target_link_libraries(ztrack_fw_headers INTERFACE ztrack_core)

add_executable(ztrack-fw-paper-host paper_host.cpp)
target_link_libraries(ztrack-fw-paper-host PRIVATE ztrack_fw_headers)
ztrack_warnings(ztrack-fw-paper-host)

ztrack_add_cpputest(test_firmware SOURCES test_paper_loop.cpp test_fmt.cpp LIBS ztrack_fw_headers
  LABELS firmware)

add_test(NAME fw_host.paper_program COMMAND ztrack-fw-paper-host float-dplant)
set_tests_properties(fw_host.paper_program PROPERTIES LABELS "unit;firmware" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "steps_failed=0" FAIL_REGULAR_EXPRESSION "\nstatus=[^o]")

# The firmware's scenario is scenarios/paper.json, generated (platform/cortex-m/gen_paper_scenario.py)
# into a committed header: fails when the JSON and the header drift apart.
if(NOT CMAKE_CROSSCOMPILING AND ZTRACK_PYTHON3)
  add_test(NAME fw_host.paper_scenario_in_sync
    COMMAND ${ZTRACK_PYTHON3} ${PROJECT_SOURCE_DIR}/platform/cortex-m/gen_paper_scenario.py
            ${PROJECT_SOURCE_DIR}/scenarios/paper.json
            --check ${PROJECT_SOURCE_DIR}/platform/cortex-m/include/ztrack_fw/paper_scenario_generated.hpp)
  set_tests_properties(fw_host.paper_scenario_in_sync PROPERTIES LABELS "unit;firmware" TIMEOUT 60)
endif()

# The ECU-in-the-loop run of ztrack-fw-ecu (ztrack_fw/ecu_loop.hpp) on the host.
add_executable(ztrack-fw-ecu-host ecu_host.cpp)
target_link_libraries(ztrack-fw-ecu-host PRIVATE ztrack_fw_headers ztrack_hal)
ztrack_warnings(ztrack-fw-ecu-host)
add_test(NAME fw_host.ecu_program COMMAND ztrack-fw-ecu-host run)
add_test(NAME fw_host.ecu_stale_pose COMMAND ztrack-fw-ecu-host stale-pose)
set_tests_properties(fw_host.ecu_program PROPERTIES LABELS "unit;firmware;ecu" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "steps_failed=0" FAIL_REGULAR_EXPRESSION "\nstatus=[^o]")
set_tests_properties(fw_host.ecu_stale_pose PROPERTIES LABELS "unit;firmware;ecu" TIMEOUT 120
  PASS_REGULAR_EXPRESSION "stale_pose_verdict=PASS")
