# The dependency rules of docs/architecture.md on the real tree (platform/ never includes
# or links sim/; core/ headers include no OS and no hal/ header), and the same check on a
# tree with planted violations (planted/), which it must refuse, naming each.
set(zt_rules ${PROJECT_SOURCE_DIR}/cmake/ZtrackCheckIncludeRules.cmake)
add_test(NAME arch.include_rules COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${zt_rules})
add_test(NAME arch.include_rules_catch_planted
  COMMAND ${CMAKE_COMMAND} -DCHECK=${zt_rules} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/planted
    -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_violations.cmake)
set_tests_properties(arch.include_rules arch.include_rules_catch_planted PROPERTIES LABELS unit TIMEOUT 60)
# docs/architecture.md's dependency diagram is the one scripts/arch_graph.py derives from the tree.
if(ZTRACK_PYTHON3)
  add_test(NAME arch.diagram_in_sync
    COMMAND ${ZTRACK_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/arch_graph.py --check ${PROJECT_SOURCE_DIR}/docs/architecture.md)
  set_tests_properties(arch.diagram_in_sync PROPERTIES LABELS unit TIMEOUT 60)
endif()
