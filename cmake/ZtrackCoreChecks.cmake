# Test wiring shared by the core's test directories: the freestanding compile check, the
# core header source rules, the Cortex-M4F compile check and the no-heap test programs.
include_guard(GLOBAL)
set(ZTRACK_CORE_CHECKS_DIR ${CMAKE_CURRENT_LIST_DIR})

# ztrack_add_freestanding_check(<target> SOURCE <file.cpp> LIBS <libs...>)
# OBJECT library compiling SOURCE with -fno-exceptions -fno-rtti and the project warnings.
function(ztrack_add_freestanding_check target)
  cmake_parse_arguments(A "" "SOURCE" "LIBS" ${ARGN})
  add_library(${target} OBJECT ${A_SOURCE})
  target_link_libraries(${target} PRIVATE ${A_LIBS})
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
  ztrack_warnings(${target})
endfunction()

# ztrack_add_header_rules_test(<test> HEADERS <absolute paths...> LABELS <labels...>)
# CTest test: the headers include no OS/heap header and name no forbidden facility
# (ZtrackCheckCoreHeaders.cmake).
function(ztrack_add_header_rules_test name)
  cmake_parse_arguments(A "" "" "HEADERS;LABELS" ${ARGN})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} "-DHEADERS=${A_HEADERS}" -P ${ZTRACK_CORE_CHECKS_DIR}/ZtrackCheckCoreHeaders.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}")
endfunction()

# ztrack_add_cortex_m_compile_check(<test> SOURCE <file.cpp> OUT <object> INC <dirs...>
#   [SYS_INC <dirs...>] [FORBID_DOUBLE] [FLOAT_ONLY_DEFINE <macro>] LABELS <labels...>)
# CTest test: SOURCE compiles for a Cortex-M4F and needs no heap, exceptions, RTTI or stdio
# (and, as asked, no software double: ZtrackCortexMCheck.cmake). Host builds only; without
# arm-none-eabi-g++ the test is not registered and configure says so.
function(ztrack_add_cortex_m_compile_check name)
  cmake_parse_arguments(A "FORBID_DOUBLE" "SOURCE;OUT;FLOAT_ONLY_DEFINE" "INC;SYS_INC;LABELS" ${ARGN})
  if(CMAKE_CROSSCOMPILING)
    return()
  endif()
  find_program(ZTRACK_ARM_CXX arm-none-eabi-g++)
  find_program(ZTRACK_ARM_NM arm-none-eabi-nm)
  if(NOT ZTRACK_ARM_CXX OR NOT ZTRACK_ARM_NM)
    message(WARNING "${name} NOT registered: arm-none-eabi-g++/nm not found "
                    "(scripts/lib/common.sh installs gcc-arm-none-eabi)")
    return()
  endif()
  set(opts)
  if(A_FORBID_DOUBLE)
    list(APPEND opts -DFORBID_DOUBLE=ON)
  endif()
  if(A_FLOAT_ONLY_DEFINE)
    list(APPEND opts -DFLOAT_ONLY_DEFINE=${A_FLOAT_ONLY_DEFINE})
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCXX=${ZTRACK_ARM_CXX} -DNM=${ZTRACK_ARM_NM} -DSRC=${A_SOURCE}
      -DOUT=${A_OUT} "-DINC=${A_INC}" "-DSYS_INC=${A_SYS_INC}" "-DWARNINGS=${ZTRACK_WARNING_FLAGS}" ${opts}
      -P ${ZTRACK_CORE_CHECKS_DIR}/ZtrackCortexMCheck.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}" TIMEOUT 300)
endfunction()

# ztrack_add_no_alloc_test(<test> TARGET <exe> SOURCE <file.cpp> LIBS <libs...> LABELS <labels...>
#   [PASS_FAIL_OUTPUT])
# Plain executable (not CppUTest: its leak detector replaces operator new too) linked with the
# allocation counter (tests/support/alloc_counter.cpp); exit code 0 = pass. PASS_FAIL_OUTPUT:
# CTest also matches "PASS" / "FAIL" in its output.
function(ztrack_add_no_alloc_test name)
  cmake_parse_arguments(A "PASS_FAIL_OUTPUT" "TARGET;SOURCE" "LIBS;LABELS" ${ARGN})
  add_executable(${A_TARGET} ${A_SOURCE})
  target_link_libraries(${A_TARGET} PRIVATE ztrack_alloc_counter ${A_LIBS})
  ztrack_warnings(${A_TARGET})
  add_test(NAME ${name} COMMAND ${A_TARGET})
  set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}" TIMEOUT 60)
  if(A_PASS_FAIL_OUTPUT)
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")
  endif()
endfunction()
