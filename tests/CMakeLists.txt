# Unit tests (CppUTest), one directory per area of the code they pin.
add_library(ztrack_test_main STATIC support/main.cpp)
target_link_libraries(ztrack_test_main PUBLIC CppUTest::CppUTest)
target_include_directories(ztrack_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# Allocation counter of the no-alloc test programs (global operator new/delete and glibc
# malloc replacements): an OBJECT library, so its definitions are linked into each program.
add_library(ztrack_alloc_counter OBJECT support/alloc_counter.cpp)
target_include_directories(ztrack_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
ztrack_warnings(ztrack_alloc_counter)

# ztrack_add_freestanding_check, ztrack_add_header_rules_test,
# ztrack_add_cortex_m_compile_check, ztrack_add_no_alloc_test.
include(ZtrackCoreChecks)

# The source rules on every core header, not only on the ones a test directory lists
# (planner/, math/pose.hpp, status.hpp, ... were in none); math/scalar.hpp is the one
# header allowed <cmath> and std:: math.
file(GLOB_RECURSE ztrack_core_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/include/*.hpp)
list(FILTER ztrack_core_headers EXCLUDE REGEX "/ztrack/math/scalar\\.hpp$")
ztrack_add_header_rules_test(core.header_rules HEADERS ${ztrack_core_headers} LABELS unit)

file(GLOB ztrack_test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS ztrack_test_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# What the VM suites (label vcan) run from the build tree: scripts/test builds only these in
# host-release (the host suite itself runs in the host-asan build).
add_custom_target(ztrack_vm_programs)
foreach(t IN ITEMS ztrack-ecu ztrack-sim test_socketcan_vm isotp_kernel_peer ztrack-replay ztrack-fault-relay ztrack-route)
  if(TARGET ${t})
    add_dependencies(ztrack_vm_programs ${t})
  endif()
endforeach()
