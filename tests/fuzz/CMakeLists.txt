# libFuzzer targets (docs/fuzzing.md): only with ZTRACK_FUZZ (preset host-fuzz, clang-14); every
# project library of that build is instrumented (ASan + UBSan + fuzzer coverage, top-level
# CMakeLists.txt). Each fuzzer has a committed seed corpus in corpus/<name>/ (made by
# make_corpus.py) and a CTest smoke run (label fuzz) over it; scripts/fuzz runs them longer.
if(NOT ZTRACK_FUZZ)
  return()
endif()

set(ZTRACK_FUZZ_SMOKE_SECONDS 8 CACHE STRING "Seconds of fuzzing per fuzzer in the CTest smoke run (label fuzz)")
add_custom_target(ztrack_fuzzers)

# ztrack_add_fuzzer(NAME SOURCES ... LIBS ...): the fuzzer NAME, its ctest fuzz.NAME (the seed
# corpus, then fuzzing for ZTRACK_FUZZ_SMOKE_SECONDS; new inputs go to the build tree, never
# into the committed corpus).
function(ztrack_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${F_INCLUDES})
  target_compile_definitions(${name} PRIVATE ZTRACK_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  ztrack_warnings(${name})
  add_dependencies(ztrack_fuzzers ${name})
  add_test(NAME fuzz.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:${name}> ${ZTRACK_FUZZ_SMOKE_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

ztrack_add_fuzzer(fuzz_ecu_step SOURCES fuzz_ecu_step.cpp
  LIBS ztrack_app_instances ztrack_ecu_config ztrack_hal ztrack_core)
ztrack_add_fuzzer(fuzz_ecu_config SOURCES fuzz_ecu_config.cpp
  LIBS ztrack_ecu_config ztrack_app_instances ztrack_core)
ztrack_add_fuzzer(fuzz_scenario SOURCES fuzz_scenario.cpp
  LIBS ztrack_sim ztrack_core)
find_package(nlohmann_json 3 REQUIRED)
ztrack_add_fuzzer(fuzz_planner SOURCES fuzz_planner.cpp LIBS ztrack_core)
# plan_cli.cpp is compiled into the fuzzer itself (ztrack-plan has no library of its own).
ztrack_add_fuzzer(fuzz_plan_line SOURCES fuzz_plan_line.cpp ${PROJECT_SOURCE_DIR}/sim/plan/plan_cli.cpp
  LIBS ztrack_core ztrack_cli nlohmann_json::nlohmann_json INCLUDES ${PROJECT_SOURCE_DIR}/sim/plan)

# The staleness property is live: tightened by 20 ms it fails on the seed in which the pose
# stream stops during TRACKING (the ECU rightly tracks until the pose is 50 ms old).
add_test(NAME fuzz.fuzz_ecu_step.oracle_fires
         COMMAND fuzz_ecu_step ${CMAKE_CURRENT_SOURCE_DIR}/corpus/fuzz_ecu_step/engage_pose_lost)
set_tests_properties(fuzz.fuzz_ecu_step.oracle_fires PROPERTIES LABELS fuzz TIMEOUT 60
  ENVIRONMENT ZT_FUZZ_ORACLE_MARGIN_US=20000 PASS_REGULAR_EXPRESSION "PROPERTY VIOLATED.*TRACKING with 0x11[01]")

# The route upload path (ISO-TP receiver + SecOC check with the mbedTLS CMAC): only where the
# Linux SecOC backend is built.
if(TARGET ztrack_platform_linux_secoc)
  ztrack_add_fuzzer(fuzz_route_rx SOURCES fuzz_route_rx.cpp LIBS ztrack_platform_linux_secoc ztrack_core)
endif()
