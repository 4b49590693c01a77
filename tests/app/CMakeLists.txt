# Application step (ControlApp) and the geometric trackers it hosts.
ztrack_add_cpputest(test_app SOURCES test_control_app.cpp test_geometric.cpp LIBS ztrack_core LABELS app)

# Core source rules on the headers owned here (shared checker of tests/control).
set(_zt_app_headers
  ${PROJECT_SOURCE_DIR}/core/include/ztrack/app/control_app.hpp
  ${PROJECT_SOURCE_DIR}/core/include/ztrack/app/control_types.hpp
  ${PROJECT_SOURCE_DIR}/core/include/ztrack/control/pure_pursuit.hpp
  ${PROJECT_SOURCE_DIR}/core/include/ztrack/control/stanley.hpp
  ${PROJECT_SOURCE_DIR}/core/include/ztrack/control/reference_projection.hpp)
if(EXISTS ${PROJECT_SOURCE_DIR}/tests/control/check_core_headers.cmake)
  add_test(NAME app.header_rules
    COMMAND ${CMAKE_COMMAND} "-DHEADERS=${_zt_app_headers}"
      -P ${PROJECT_SOURCE_DIR}/tests/control/check_core_headers.cmake)
  set_tests_properties(app.header_rules PROPERTIES LABELS "unit;app")
endif()

# No heap in ControlApp (plain executable: it replaces operator new).
add_executable(test_app_no_alloc test_app_no_alloc.cpp)
target_link_libraries(test_app_no_alloc PRIVATE ztrack_core)
ztrack_warnings(test_app_no_alloc)
add_test(NAME app.no_alloc COMMAND test_app_no_alloc)
set_tests_properties(app.no_alloc PROPERTIES LABELS "unit;app" TIMEOUT 60)

# Cortex-M4F compile of ControlApp<float> (every controller): no heap, exceptions or double math.
find_program(ZTRACK_ARM_CXX arm-none-eabi-g++)
find_program(ZTRACK_ARM_NM arm-none-eabi-nm)
if(ZTRACK_ARM_CXX AND ZTRACK_ARM_NM AND NOT CMAKE_CROSSCOMPILING)
  get_target_property(_zt_app_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  add_test(NAME app.cortex_m4f_build
    COMMAND ${CMAKE_COMMAND} -DCXX=${ZTRACK_ARM_CXX} -DNM=${ZTRACK_ARM_NM}
      -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/cortex_m_app.cpp
      -DINC=${PROJECT_SOURCE_DIR}/core/include "-DSYS_INC=${_zt_app_eigen_inc}"
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/app_cortex_m4f.o
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cortex_m.cmake)
  set_tests_properties(app.cortex_m4f_build PROPERTIES LABELS "unit;app;firmware" TIMEOUT 300)
endif()
