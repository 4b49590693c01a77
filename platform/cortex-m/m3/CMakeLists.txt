# Cortex-M3 (no FPU, soft-float ABI) firmware for QEMU's mps2-an385 (toolchain/arm-none-eabi-cortex-m3.cmake,
# preset cortex-m3): the fixed-point proof of issue 14. Reuses the Cortex-M runtime of
# platform/cortex-m (start-up, semihosting, SysTick, text formatting) and its linker script: the
# an385's memory map is the an386's (QEMU hw/arm/mps2.c maps both FPGA images alike: 4 MiB
# ZBT SSRAM1 at 0x0, 4 MiB SSRAM2/3 at 0x20000000); the CPACR write of Reset_Handler is RAZ/WI
# on a core without FPU.
enable_language(ASM)

set(ZT_CM ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(ZTRACK_FW_M3_LINKER_SCRIPT ${ZT_CM}/mps2-an386.ld)
set(ZTRACK_FW_M3_RUN ${CMAKE_CURRENT_SOURCE_DIR}/run-qemu-an385.sh)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
find_program(ZTRACK_ARM_NM NAMES arm-none-eabi-nm REQUIRED)

add_library(ztrack_fw_m3_runtime OBJECT ${ZT_CM}/src/startup.cpp ${ZT_CM}/src/semihosting.cpp)
target_include_directories(ztrack_fw_m3_runtime PUBLIC ${ZT_CM}/include)
ztrack_warnings(ztrack_fw_m3_runtime)

# The fixed-point code in its own translation unit: its object is what the nm check reads.
add_library(ztrack_fw_m3_fixed OBJECT src/fixed_vectors.cpp)
target_include_directories(ztrack_fw_m3_fixed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${ZT_CM}/include)
target_link_libraries(ztrack_fw_m3_fixed PRIVATE ztrack_core)
ztrack_warnings(ztrack_fw_m3_fixed)

set(check_no_float ${CMAKE_CURRENT_SOURCE_DIR}/check_no_float.cmake)
add_executable(ztrack-fw-m3-fixed src/fixed_main.cpp
  $<TARGET_OBJECTS:ztrack_fw_m3_fixed> $<TARGET_OBJECTS:ztrack_fw_m3_runtime>)
set_target_properties(ztrack-fw-m3-fixed PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${ZTRACK_FW_M3_LINKER_SCRIPT})
target_include_directories(ztrack-fw-m3-fixed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${ZT_CM}/include)
target_link_libraries(ztrack-fw-m3-fixed PRIVATE ztrack_core)
target_link_options(ztrack-fw-m3-fixed PRIVATE -T${ZTRACK_FW_M3_LINKER_SCRIPT}
  -Wl,-Map=$<TARGET_FILE_DIR:ztrack-fw-m3-fixed>/ztrack-fw-m3-fixed.map -Wl,--print-memory-usage)
ztrack_warnings(ztrack-fw-m3-fixed)
# The build fails if the fixed-point object or the linked image needs a floating-point helper.
add_custom_command(TARGET ztrack-fw-m3-fixed POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DNM=${ZTRACK_ARM_NM} "-DOBJECTS=$<TARGET_OBJECTS:ztrack_fw_m3_fixed>"
    -DELF=$<TARGET_FILE:ztrack-fw-m3-fixed> -P ${check_no_float}
  COMMAND ${CMAKE_SIZE} $<TARGET_FILE:ztrack-fw-m3-fixed>
  COMMAND_EXPAND_LISTS VERBATIM)

# The image's hashes equal the recorded host value (exit status 0 and the match line).
add_test(NAME fw.m3.fixed_vectors COMMAND ${ZTRACK_FW_M3_RUN} $<TARGET_FILE:ztrack-fw-m3-fixed>)
set_tests_properties(fw.m3.fixed_vectors PROPERTIES LABELS "firmware;fixed" TIMEOUT 300
  PASS_REGULAR_EXPRESSION "hash combined 0x[0-9a-f]+ matches the recorded host hash"
  FAIL_REGULAR_EXPRESSION "MISMATCH|FAULT|ASSERT")

# Host reference: the same vectors compiled at build time with the build machine's C++ compiler
# (tests/math/fixed_hash_host.cpp); every per-primitive hash must be identical (bit identity).
find_program(ZTRACK_HOST_CXX NAMES c++ g++ REQUIRED DOC "host C++ compiler for the reference hashes")
set(host_src ${PROJECT_SOURCE_DIR}/tests/math/fixed_hash_host.cpp)
set(host_exe ${CMAKE_CURRENT_BINARY_DIR}/ztrack-fixed-hash-host)
add_custom_command(OUTPUT ${host_exe}
  COMMAND ${ZTRACK_HOST_CXX} -std=c++17 -O2 -MD -MF ${host_exe}.d
    "-D$<JOIN:$<TARGET_PROPERTY:ztrack_core,INTERFACE_COMPILE_DEFINITIONS>,;-D>"
    -I${PROJECT_SOURCE_DIR}/core/include -I${CMAKE_CURRENT_SOURCE_DIR}/include
    "-isystem$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;-isystem>"
    ${host_src} -o ${host_exe}
  DEPENDS ${host_src} DEPFILE ${host_exe}.d
  COMMENT "Host reference build of the fixed-point vectors (${ZTRACK_HOST_CXX})"
  COMMAND_EXPAND_LISTS VERBATIM)
add_custom_target(ztrack-fixed-hash-host ALL DEPENDS ${host_exe})
add_test(NAME fw.m3.fixed_matches_host
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_hashes.py ${host_exe}
    -- ${ZTRACK_FW_M3_RUN} $<TARGET_FILE:ztrack-fw-m3-fixed>)
set_tests_properties(fw.m3.fixed_matches_host PROPERTIES LABELS "firmware;fixed" TIMEOUT 300)

# The nm check rejects floating point: a probe object that multiplies doubles must fail it.
add_library(ztrack_fw_m3_float_probe OBJECT EXCLUDE_FROM_ALL src/float_probe.cpp)
target_link_libraries(ztrack_fw_m3_float_probe PRIVATE ztrack_core)
add_custom_target(ztrack-fw-m3-float-probe-check
  COMMAND ${CMAKE_COMMAND} -DNM=${ZTRACK_ARM_NM} "-DOBJECTS=$<TARGET_OBJECTS:ztrack_fw_m3_float_probe>"
    -P ${check_no_float}
  COMMAND_EXPAND_LISTS VERBATIM)
add_dependencies(ztrack-fw-m3-float-probe-check ztrack_fw_m3_float_probe)
add_test(NAME fw.m3.float_helper_rejected
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ztrack-fw-m3-float-probe-check)
set_tests_properties(fw.m3.float_helper_rejected PROPERTIES LABELS firmware TIMEOUT 120
  PASS_REGULAR_EXPRESSION "uses floating-point helper\\(s\\): .*__aeabi_")

# Flash/RAM of the image against the firmware budget (64 KiB / 16 KiB).
set(ZTRACK_FW_FLASH_BUDGET 65536 CACHE STRING "firmware flash budget, bytes")
set(ZTRACK_FW_RAM_BUDGET 16384 CACHE STRING "firmware RAM budget (data+bss+stack), bytes")
add_test(NAME fw.m3.size_budget COMMAND ${Python3_EXECUTABLE} ${ZT_CM}/check_size.py
  ${CMAKE_SIZE} $<TARGET_FILE:ztrack-fw-m3-fixed> ${ZTRACK_FW_FLASH_BUDGET} ${ZTRACK_FW_RAM_BUDGET})
set_tests_properties(fw.m3.size_budget PROPERTIES LABELS firmware TIMEOUT 30)

# ---- The paper's closed loop on the M3 (include/ztrack_fw_m3/loop.hpp; the path is a generated table) ----
# Controller TU (trajectory, TrackingController in Fixed, the path table): nm-checked like the vectors.
add_library(ztrack_fw_m3_loop_control OBJECT src/loop_control.cpp)
target_include_directories(ztrack_fw_m3_loop_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${ZT_CM}/include)
target_link_libraries(ztrack_fw_m3_loop_control PRIVATE ztrack_core)
# Without the actuator compensation (app/tracking_controller.hpp): the 64 KiB flash budget.
target_compile_definitions(ztrack_fw_m3_loop_control PRIVATE ZTRACK_ACTUATOR_COMPENSATION=0)
ztrack_warnings(ztrack_fw_m3_loop_control)
# Plant TU (double, soft-float on the M3): not checked, by design. No FMA contraction, so that
# its double arithmetic gives the same bits on every target (aarch64 would fuse a*b+c).
add_library(ztrack_fw_m3_loop_plant OBJECT src/loop_plant.cpp)
target_compile_options(ztrack_fw_m3_loop_plant PRIVATE -ffp-contract=off)
target_include_directories(ztrack_fw_m3_loop_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${ZT_CM}/include)
target_link_libraries(ztrack_fw_m3_loop_plant PRIVATE ztrack_core)
ztrack_warnings(ztrack_fw_m3_loop_plant)
add_executable(ztrack-fw-m3-loop src/loop_main.cpp $<TARGET_OBJECTS:ztrack_fw_m3_loop_control>
  $<TARGET_OBJECTS:ztrack_fw_m3_loop_plant> $<TARGET_OBJECTS:ztrack_fw_m3_runtime>)
set_target_properties(ztrack-fw-m3-loop PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${ZTRACK_FW_M3_LINKER_SCRIPT})
target_include_directories(ztrack-fw-m3-loop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${ZT_CM}/include)
target_link_libraries(ztrack-fw-m3-loop PRIVATE ztrack_core)
# The default 6 KiB of stack (no planner in the image: the path is a generated table).
target_link_options(ztrack-fw-m3-loop PRIVATE -T${ZTRACK_FW_M3_LINKER_SCRIPT}
  -Wl,-Map=$<TARGET_FILE_DIR:ztrack-fw-m3-loop>/ztrack-fw-m3-loop.map -Wl,--print-memory-usage)
ztrack_warnings(ztrack-fw-m3-loop)
add_custom_command(TARGET ztrack-fw-m3-loop POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DNM=${ZTRACK_ARM_NM} "-DOBJECTS=$<TARGET_OBJECTS:ztrack_fw_m3_loop_control>"
    -P ${check_no_float}
  COMMAND ${CMAKE_SIZE} $<TARGET_FILE:ztrack-fw-m3-loop>
  COMMAND_EXPAND_LISTS VERBATIM)
add_test(NAME fw.m3.loop COMMAND ${ZTRACK_FW_M3_RUN} $<TARGET_FILE:ztrack-fw-m3-loop>)
set_tests_properties(fw.m3.loop PROPERTIES LABELS "firmware;fixed" TIMEOUT 600
  ENVIRONMENT "ZT_QEMU_TIMEOUT=580" FAIL_REGULAR_EXPRESSION "FAULT|ASSERT|MISMATCH"
  PASS_REGULAR_EXPRESSION "hash loop_commands 0x[0-9a-f]+ matches the recorded host hash")

# The closed-loop image within the firmware budget (64 KiB flash / 16 KiB RAM incl. the stack).
add_test(NAME fw.m3.loop_size_budget COMMAND ${Python3_EXECUTABLE} ${ZT_CM}/check_size.py
  ${CMAKE_SIZE} $<TARGET_FILE:ztrack-fw-m3-loop> ${ZTRACK_FW_FLASH_BUDGET} ${ZTRACK_FW_RAM_BUDGET})
set_tests_properties(fw.m3.loop_size_budget PROPERTIES LABELS "firmware;fixed" TIMEOUT 30)

set(loop_host_exe ${CMAKE_CURRENT_BINARY_DIR}/ztrack-fixed-loop-host)
set(loop_host_srcs ${PROJECT_SOURCE_DIR}/tests/math/fixed_loop_host.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/loop_control.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/loop_plant.cpp)
add_custom_command(OUTPUT ${loop_host_exe}
  COMMAND ${ZTRACK_HOST_CXX} -std=c++17 -O2 -ffp-contract=off -MD -MF ${loop_host_exe}.d
    "-D$<JOIN:$<TARGET_PROPERTY:ztrack_core,INTERFACE_COMPILE_DEFINITIONS>,;-D>"
    -I${PROJECT_SOURCE_DIR}/core/include -I${CMAKE_CURRENT_SOURCE_DIR}/include
    "-isystem$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;-isystem>"
    ${loop_host_srcs} -o ${loop_host_exe}
  DEPENDS ${loop_host_srcs} DEPFILE ${loop_host_exe}.d
  COMMENT "Host reference build of the M3 closed loop (${ZTRACK_HOST_CXX})"
  COMMAND_EXPAND_LISTS VERBATIM)
add_custom_target(ztrack-fixed-loop-host ALL DEPENDS ${loop_host_exe})
add_test(NAME fw.m3.loop_matches_host
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_hashes.py ${loop_host_exe}
    -- ${ZTRACK_FW_M3_RUN} $<TARGET_FILE:ztrack-fw-m3-loop>)
set_tests_properties(fw.m3.loop_matches_host PROPERTIES LABELS "firmware;fixed" TIMEOUT 600
  ENVIRONMENT "ZT_QEMU_TIMEOUT=580")
