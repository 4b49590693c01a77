# Linux platform tests. Host unit tests (no CAN needed) always; the SocketCAN test
# binary and the VM suite (vcan.suite, label vcan) only with ZTRACK_VCAN_TESTS.
ztrack_add_cpputest(test_platform_linux SOURCES test_platform_linux_host.cpp
  LIBS ztrack_platform_linux LABELS platform TIMEOUT 60)

# Runs inside the VM only (needs vcan0): built always so it cannot rot, never
# registered for the host.
add_executable(test_socketcan_vm test_socketcan_vm.cpp)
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
endif()

# ECU application + simulated CAN vehicle on the loopback bus, virtual time (host).
ztrack_add_cpputest(test_vehicle_can SOURCES test_vehicle_can_host.cpp ${PROJECT_SOURCE_DIR}/sim/vehicle_can_node.cpp
  LIBS ztrack_platform_linux ztrack_sim ztrack_app_instances LABELS platform TIMEOUT 120)
target_include_directories(test_vehicle_can PRIVATE ${PROJECT_SOURCE_DIR}/sim ${PROJECT_SOURCE_DIR}/platform/linux)
target_compile_definitions(test_vehicle_can PRIVATE ZTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
