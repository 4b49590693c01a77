# Cortex-M4F firmware for QEMU's mps2-an386 (toolchain/arm-none-eabi-cortex-m4f.cmake,
# preset cortex-m4f): bare-metal runtime, the self-test images and ztrack-fw-paper,
# the paper's closed loop in float. Tests run the images through run-qemu.sh.
enable_language(ASM)

set(ZTRACK_FW_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2-an386.ld)
set(ZTRACK_FW_RUN ${CMAKE_CURRENT_SOURCE_DIR}/run-qemu.sh)
find_package(Python3 COMPONENTS Interpreter REQUIRED)

# Runtime: start-up, vectors, fault handlers, semihosting. An OBJECT library so the
# vector table is always linked (an archive member nobody references would be dropped).
add_library(ztrack_fw_runtime OBJECT src/startup.cpp src/semihosting.cpp)
target_include_directories(ztrack_fw_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
ztrack_warnings(ztrack_fw_runtime)

# ztrack_add_firmware(NAME SOURCES s... [LIBS l...] [DEFINITIONS d...])
function(ztrack_add_firmware name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:ztrack_fw_runtime>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${ZTRACK_FW_LINKER_SCRIPT})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -T${ZTRACK_FW_LINKER_SCRIPT}
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--print-memory-usage)
  ztrack_warnings(${name})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}> VERBATIM)
endfunction()

# Self-test images: 0 checks, 1 exit status 7, 2 undefined instruction, 3 assert.
foreach(mode 0 1 2 3)
  ztrack_add_firmware(ztrack-fw-selftest${mode} SOURCES src/selftest_main.cpp
    DEFINITIONS ZTRACK_FW_SELFTEST_MODE=${mode})
endforeach()

add_test(NAME fw.selftest COMMAND ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-selftest0>)
set_tests_properties(fw.selftest PROPERTIES LABELS firmware TIMEOUT 60
  PASS_REGULAR_EXPRESSION "selftest failures=0" FAIL_REGULAR_EXPRESSION "FAIL ")
# Exit status and reports must reach the host: checked by expect_exit.py.
set(expect ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.py)
add_test(NAME fw.exit_status_propagates
  COMMAND ${expect} 7 "deliberate exit status 7" ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-selftest1>)
add_test(NAME fw.fault_reports_and_exits
  COMMAND ${expect} 3 "FAULT UsageFault CFSR=0x00010000" ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-selftest2>)
add_test(NAME fw.assert_reports_and_exits
  COMMAND ${expect} 2 "ASSERT .*selftest_main.cpp:[0-9]+ .*g_float_in < 0.0f" ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-selftest3>)
set_tests_properties(fw.exit_status_propagates fw.fault_reports_and_exits fw.assert_reports_and_exits
  PROPERTIES LABELS firmware TIMEOUT 60)

# The link must fail when anything pulls in a heap allocator (linker-script ASSERT).
add_executable(ztrack-fw-heap-probe EXCLUDE_FROM_ALL src/heap_probe.cpp $<TARGET_OBJECTS:ztrack_fw_runtime>)
target_include_directories(ztrack-fw-heap-probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_options(ztrack-fw-heap-probe PRIVATE -T${ZTRACK_FW_LINKER_SCRIPT})
add_test(NAME fw.heap_link_rejected
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ztrack-fw-heap-probe)
set_tests_properties(fw.heap_link_rejected PROPERTIES LABELS firmware TIMEOUT 120
  PASS_REGULAR_EXPRESSION "heap allocator linked")

# The paper's closed loop in float (ztrack_fw/paper_loop.hpp, shared with tests/firmware).
# Without the actuator compensation's code (app/tracking_controller.hpp): it does not fit the budget.
ztrack_add_firmware(ztrack-fw-paper SOURCES src/paper_main.cpp LIBS ztrack_core DEFINITIONS ZTRACK_ACTUATOR_COMPENSATION=0)

# Flash/RAM budget of the firmware with its 64-segment trajectory.
set(ZTRACK_FW_FLASH_BUDGET 65536 CACHE STRING "ztrack-fw-paper flash budget, bytes")
set(ZTRACK_FW_RAM_BUDGET 16384 CACHE STRING "ztrack-fw-paper RAM budget (data+bss+stack), bytes")
add_test(NAME fw.size_budget COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_size.py
  ${CMAKE_SIZE} $<TARGET_FILE:ztrack-fw-paper> ${ZTRACK_FW_FLASH_BUDGET} ${ZTRACK_FW_RAM_BUDGET})
set_tests_properties(fw.size_budget PROPERTIES LABELS firmware TIMEOUT 30)

# Host reference: the same loop (tests/firmware/paper_host.cpp) compiled at build time
# with the build machine's C++ compiler, same core defines, float controller against a
# double plant like the firmware. Its figures are what the firmware must reproduce.
find_program(ZTRACK_HOST_CXX NAMES c++ g++ REQUIRED DOC "host C++ compiler for the firmware's reference figures")
set(host_src ${PROJECT_SOURCE_DIR}/tests/firmware/paper_host.cpp)
set(host_exe ${CMAKE_CURRENT_BINARY_DIR}/ztrack-fw-paper-host)
set(host_ref ${CMAKE_CURRENT_BINARY_DIR}/paper_host_reference.txt)
add_custom_command(OUTPUT ${host_exe}
  COMMAND ${ZTRACK_HOST_CXX} -std=c++17 -O2 -MD -MF ${host_exe}.d
    "-D$<JOIN:$<TARGET_PROPERTY:ztrack_core,INTERFACE_COMPILE_DEFINITIONS>,;-D>"
    -I${PROJECT_SOURCE_DIR}/core/include -I${CMAKE_CURRENT_SOURCE_DIR}/include
    "-isystem$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;-isystem>"
    ${host_src} -o ${host_exe}
  DEPENDS ${host_src} DEPFILE ${host_exe}.d
  COMMENT "Host reference build of the paper loop (${ZTRACK_HOST_CXX})"
  COMMAND_EXPAND_LISTS VERBATIM)
add_custom_command(OUTPUT ${host_ref}
  COMMAND ${host_exe} float-dplant --out ${host_ref}
  DEPENDS ${host_exe} COMMENT "Host reference figures of the paper loop" VERBATIM)
add_custom_target(ztrack-fw-paper-host-reference ALL DEPENDS ${host_ref})

# Tolerances: the positions are floats about 200 m from the origin (ulp 15 um), so the
# tracking errors, differences of such floats, are multiples of ~15 um and newlib's and
# glibc's float libm (sinf, atan2f, ...) move them by a few ulps: 0.1 mm on the errors,
# 0.5 mm on the final position. A float plant would be ~300x worse (tests/firmware).
add_test(NAME fw.paper_matches_host
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_figures.py ${host_ref}
    --exact status --exact segments --exact steps --exact first_failure
    --exact nan_input_status --exact nan_input_command_finite
    --tol path_length_m=0.0005 --tol trajectory_duration_s=0.0001
    --tol steps_ok=2 --tol steps_degraded=2 --tol steps_failed=0
    --tol final_error_m=0.0001 --tol steady_max_error_m=0.0001 --tol max_error_m=0.001
    --tol final_x_m=0.0005 --tol final_y_m=0.0005 --tol final_psi_rad=0.0001
    -- ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-paper>)
set_tests_properties(fw.paper_matches_host PROPERTIES LABELS firmware TIMEOUT 300)

# ---- ztrack-fw-ecu: the whole ECU step (EcuApp frames in, frames out) against the simulated
# vehicle and plant through the loopback bus (ztrack_fw/ecu_loop.hpp, src/ecu_main.cpp);
# ztrack-fw-ecu-stale stops the POSE frames mid-run. Host reference: tests/firmware/ecu_host.cpp.
foreach(img ztrack-fw-ecu ztrack-fw-ecu-stale)
  ztrack_add_firmware(${img} SOURCES src/ecu_main.cpp LIBS ztrack_core ztrack_hal
    DEFINITIONS $<$<STREQUAL:${img},ztrack-fw-ecu-stale>:ZTRACK_FW_ECU_STALE_POSE=1>)
endforeach()
set(ecu_host_src ${PROJECT_SOURCE_DIR}/tests/firmware/ecu_host.cpp)
set(ecu_host_exe ${CMAKE_CURRENT_BINARY_DIR}/ztrack-fw-ecu-host)
add_custom_command(OUTPUT ${ecu_host_exe}
  COMMAND ${ZTRACK_HOST_CXX} -std=c++17 -O2 -MD -MF ${ecu_host_exe}.d
    "-D$<JOIN:$<TARGET_PROPERTY:ztrack_core,INTERFACE_COMPILE_DEFINITIONS>,;-D>"
    -I${PROJECT_SOURCE_DIR}/core/include -I${PROJECT_SOURCE_DIR}/hal/include -I${CMAKE_CURRENT_SOURCE_DIR}/include
    "-isystem$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;-isystem>"
    ${ecu_host_src} -o ${ecu_host_exe}
  DEPENDS ${ecu_host_src} DEPFILE ${ecu_host_exe}.d
  COMMENT "Host reference build of the ECU loop (${ZTRACK_HOST_CXX})" COMMAND_EXPAND_LISTS VERBATIM)
foreach(mode run stale-pose)
  set(ecu_ref_${mode} ${CMAKE_CURRENT_BINARY_DIR}/ecu_host_reference_${mode}.txt)
  add_custom_command(OUTPUT ${ecu_ref_${mode}} COMMAND ${ecu_host_exe} ${mode} --out ${ecu_ref_${mode}}
    DEPENDS ${ecu_host_exe} COMMENT "Host reference figures of the ECU loop (${mode})" VERBATIM)
endforeach()
add_custom_target(ztrack-fw-ecu-host-reference ALL DEPENDS ${ecu_ref_run} ${ecu_ref_stale-pose})
# Same tolerances as fw.paper_matches_host (newlib vs glibc float libm, a few ulps of 200 m),
# and two counts of VEHICLE_SPEED (1 mm/s) on the final speed: the speed loop acts on the
# quantised speed, so a libm ulp can move it by a count. The supervisor's and the receive
# checks' outcome must be identical.
set(ecu_exact --exact status --exact segments --exact engaged_at_us --exact steps --exact steps_failed
  --exact final_state --exact final_reason --exact rx_rejected --exact rx_decode_errors --exact tx_dropped
  --exact encode_saturations --exact fallback_steps --exact stop_state --exact stop_reason --exact standstill)
add_test(NAME fw.ecu_matches_host
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_figures.py ${ecu_ref_run} ${ecu_exact}
    --tol path_length_m=0.0005 --tol steps_ok=2 --tol steps_degraded=2
    --tol final_error_m=0.0001 --tol steady_max_error_m=0.0001 --tol max_error_m=0.001
    --tol final_x_m=0.0005 --tol final_y_m=0.0005 --tol final_psi_rad=0.0001 --tol final_v_m_s=0.002
    -- ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-ecu>)
add_test(NAME fw.ecu_stale_pose_safe_stop
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_figures.py ${ecu_ref_stale-pose} ${ecu_exact}
    --exact pose_stopped_at_us --exact safe_stop_after_us --exact stale_pose_verdict
    --tol final_x_m=0.005 --tol final_y_m=0.005 --tol final_v_m_s=0.001
    -- ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-ecu-stale>)
set_tests_properties(fw.ecu_matches_host fw.ecu_stale_pose_safe_stop PROPERTIES LABELS "firmware;ecu" TIMEOUT 300)
set_tests_properties(fw.ecu_stale_pose_safe_stop PROPERTIES PASS_REGULAR_EXPRESSION "stale_pose_verdict=PASS")

# ztrack-fw-profile: instructions per call of the control step's parts (src/profile_main.cpp).
ztrack_add_firmware(ztrack-fw-profile SOURCES src/profile_main.cpp LIBS ztrack_core)
add_test(NAME fw.profile COMMAND ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-profile>)
set_tests_properties(fw.profile PROPERTIES LABELS firmware TIMEOUT 120
  PASS_REGULAR_EXPRESSION "instr_control_step_zoh=[0-9]+")

# The route planning's instruction counts on the M4F (docs/routes.md): a figure, printed.
ztrack_add_firmware(ztrack-fw-route-plan SOURCES src/route_plan_main.cpp LIBS ztrack_core)
add_test(NAME fw.route_plan_instructions COMMAND ${ZTRACK_FW_RUN} $<TARGET_FILE:ztrack-fw-route-plan>)
set_tests_properties(fw.route_plan_instructions PROPERTIES LABELS firmware TIMEOUT 120
  PASS_REGULAR_EXPRESSION "results=0")

