# Linux platform tests. Host unit tests (no CAN needed) always; the SocketCAN test
# binary and the VM suite (vcan.suite, label vcan) only with ZTRACK_VCAN_TESTS.
ztrack_add_cpputest(test_platform_linux SOURCES test_platform_linux_host.cpp
  LIBS ztrack_platform_linux LABELS platform TIMEOUT 60)

# Runs inside the VM only (needs vcan0): built always so it cannot rot, never
# registered for the host.
add_executable(test_socketcan_vm test_socketcan_vm.cpp test_can_bus_contract_socketcan.cpp)
target_include_directories(test_socketcan_vm PRIVATE ${PROJECT_SOURCE_DIR}/tests/hal)  # the CanBus contract
target_link_libraries(test_socketcan_vm PRIVATE ztrack_platform_linux ztrack_test_main CppUTest::CppUTest)
ztrack_warnings(test_socketcan_vm)

# The VM suite: one QEMU boot running tests/vcan/vm_suite.sh, then host-side checks of
# the recorded traffic (check_vcan_run.py). Needs root or the Debian packages of
# scripts/lib/common.sh, and apt access for the kernel on first use.
if(ZTRACK_VCAN_TESTS)
  add_test(NAME vcan.suite
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vcan_tests.sh --build-dir ${CMAKE_BINARY_DIR}
            --out ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  set_tests_properties(vcan.suite PROPERTIES LABELS vcan TIMEOUT 900
    FAIL_REGULAR_EXPRESSION "FAIL:")
  # The fault-injection matrix (docs/fault-injection.md): one more VM boot, one row per fault.
  add_test(NAME vcan.faults
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fault_matrix.sh --build-dir ${CMAKE_BINARY_DIR}
            --out ${CMAKE_CURRENT_BINARY_DIR}/fault-artifacts)
  set_tests_properties(vcan.faults PROPERTIES LABELS "vcan;faults" TIMEOUT 1200
    FAIL_REGULAR_EXPRESSION "FAIL:")
endif()

# ECU application + simulated CAN vehicle on the loopback bus, virtual time (host).
ztrack_add_cpputest(test_vehicle_can SOURCES test_vehicle_can_host.cpp
  LIBS ztrack_ecu_program ztrack_sim_can LABELS platform TIMEOUT 120)
target_compile_definitions(test_vehicle_can PRIVATE ZTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# candump logs and the offline ECU replay (docs/replay.md), incl. the committed vcan log
# of tests/data/replay/ (the regression check of the ECU step).
ztrack_add_cpputest(test_ecu_replay SOURCES test_ecu_replay_host.cpp
  LIBS ztrack_ecu_program ztrack_sim_can LABELS platform TIMEOUT 120)
target_compile_definitions(test_ecu_replay PRIVATE ZTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ztrack-replay on the committed vcan log (exit 0: identical), refusing it for another
# configuration (exit 2), and python-can's CanutilsLogReader reading it.
set(ZTRACK_REPLAY_DATA ${PROJECT_SOURCE_DIR}/tests/data/replay)
add_test(NAME replay.cli_committed_log_identical
  COMMAND ztrack-replay --config ${ZTRACK_REPLAY_DATA}/ecu.json --candump ${ZTRACK_REPLAY_DATA}/ecu.candump)
set_tests_properties(replay.cli_committed_log_identical PROPERTIES LABELS "unit;platform"
  PASS_REGULAR_EXPRESSION "IDENTICAL: every produced frame equals the recorded one")
add_test(NAME replay.cli_refuses_other_configuration
  COMMAND ztrack-replay --config ${ZTRACK_REPLAY_DATA}/ecu.json --rate 50 --candump ${ZTRACK_REPLAY_DATA}/ecu.candump)
set_tests_properties(replay.cli_refuses_other_configuration PROPERTIES LABELS "unit;platform"
  PASS_REGULAR_EXPRESSION "recorded with another ECU configuration")
execute_process(COMMAND /usr/bin/python3 -c "import can" RESULT_VARIABLE ZTRACK_PY_CAN_RC OUTPUT_QUIET ERROR_QUIET)
if(ZTRACK_PY_CAN_RC EQUAL 0)
  add_test(NAME replay.python_can_reads_committed_log
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/candump_python_can.py ${ZTRACK_REPLAY_DATA}/ecu.candump)
  set_tests_properties(replay.python_can_reads_committed_log PROPERTIES LABELS "unit;platform")
else()
  message(STATUS "python3-can not found: replay.python_can_reads_committed_log not registered")
endif()

# The fault injector of the fault-injection matrix (fault_matrix.sh, inside the VM only):
# built always so it cannot rot.
add_executable(ztrack-fault-relay fault_relay.cpp)
target_link_libraries(ztrack-fault-relay PRIVATE ztrack_core)
ztrack_warnings(ztrack-fault-relay)

if(ZTRACK_VCAN_TESTS AND TARGET ztrack-route)
  # Routes over CAN (docs/routes-vm.md): one more VM boot (can-isotp, vcan0 + vcan1).
  add_test(NAME vcan.routes
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_route_tests.sh --build-dir ${CMAKE_BINARY_DIR}
            --out ${CMAKE_CURRENT_BINARY_DIR}/route-artifacts)
  set_tests_properties(vcan.routes PROPERTIES LABELS "vcan;routes" TIMEOUT 600
    FAIL_REGULAR_EXPRESSION "FAIL:" PASS_REGULAR_EXPRESSION "[0-9]+ passed, 0 failed")
endif()
