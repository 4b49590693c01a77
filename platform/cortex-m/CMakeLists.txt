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
