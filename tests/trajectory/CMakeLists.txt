ztrack_add_cpputest(test_trajectory SOURCES test_cc_trajectory.cpp LIBS ztrack_core LABELS trajectory)
ztrack_add_cpputest(test_trajectory_closed_loop SOURCES test_closed_loop.cpp LIBS ztrack_core
                    LABELS trajectory closed_loop TIMEOUT 120)

# No heap while planning, building and evaluating: a plain program (it replaces operator new
# and malloc, which CppUTest's leak detector also does), registered directly with CTest.
add_executable(test_trajectory_no_alloc test_no_alloc.cpp)
target_link_libraries(test_trajectory_no_alloc PRIVATE ztrack_core)
ztrack_warnings(test_trajectory_no_alloc)
add_test(NAME test_trajectory_no_alloc COMMAND test_trajectory_no_alloc)
set_tests_properties(test_trajectory_no_alloc PROPERTIES LABELS "unit;trajectory" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "PASS" FAIL_REGULAR_EXPRESSION "FAIL")

# The trajectory headers compile with -fno-exceptions -fno-rtti (explicit instantiations).
add_library(ztrack_trajectory_freestanding_check OBJECT freestanding_check.cpp)
target_link_libraries(ztrack_trajectory_freestanding_check PRIVATE ztrack_core)
target_compile_options(ztrack_trajectory_freestanding_check PRIVATE -fno-exceptions -fno-rtti)
ztrack_warnings(ztrack_trajectory_freestanding_check)

# Source rules of the core headers owned here, checked by the control tests' script.
set(_zt_trajectory_headers
  ${CMAKE_CURRENT_SOURCE_DIR}/../../core/include/ztrack/trajectory/cc_trajectory.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../../core/include/ztrack/trajectory/trajectory_sample.hpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../control/check_core_headers.cmake)
  add_test(NAME test_trajectory_core_header_rules
    COMMAND ${CMAKE_COMMAND} "-DHEADERS=${_zt_trajectory_headers}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/../control/check_core_headers.cmake)
  set_tests_properties(test_trajectory_core_header_rules PROPERTIES LABELS "unit;trajectory")
endif()

ztrack_add_cpputest(test_trajectory_random_paths SOURCES test_random_paths.cpp LIBS ztrack_core
                    LABELS trajectory TIMEOUT 120)
