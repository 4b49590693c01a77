ztrack_add_cpputest(test_math SOURCES test_scalar.cpp test_float_trig.cpp LIBS ztrack_core)

# Fixed-point Scalar (issue 14): arithmetic corner cases, worst error of every primitive over its
# full range, Eigen smoke test; and the bit-identity hash of the primitives' outputs, compared
# with the recorded value that the Cortex-M3 image must reproduce (platform/cortex-m/m3).
ztrack_add_cpputest(test_math_fixed SOURCES test_fixed_arith.cpp test_fixed_eigen.cpp test_fixed_segment.cpp
  LIBS ztrack_core LABELS fixed)
ztrack_add_cpputest(test_math_fixed_primitives SOURCES test_fixed_primitives.cpp
  LIBS ztrack_core LABELS fixed TIMEOUT 300)
ztrack_add_cpputest(test_math_fixed_hash SOURCES test_fixed_hash.cpp LIBS ztrack_core LABELS fixed)
target_include_directories(test_math_fixed_hash PRIVATE ${PROJECT_SOURCE_DIR}/platform/cortex-m/m3/include)

# The fixed-point headers compile with -fno-exceptions -fno-rtti (the core's rule).
ztrack_add_freestanding_check(ztrack_fixed_freestanding_check SOURCE fixed_freestanding_check.cpp
  LIBS ztrack_core)

# Host-side guard: the Cortex-M3 image's fixed-point translation unit, compiled for a Cortex-M3
# without FPU, references no floating-point helper (the cortex-m3 preset checks the image too).
find_program(ZTRACK_ARM_CXX arm-none-eabi-g++)
find_program(ZTRACK_ARM_NM arm-none-eabi-nm)
if(ZTRACK_ARM_CXX AND ZTRACK_ARM_NM AND NOT CMAKE_CROSSCOMPILING)
  set(_m3 ${PROJECT_SOURCE_DIR}/platform/cortex-m/m3)
  add_test(NAME core.fixed_cortex_m3_no_float
    COMMAND ${CMAKE_COMMAND} -DCXX=${ZTRACK_ARM_CXX} -DNM=${ZTRACK_ARM_NM}
      -DSRC=${_m3}/src/fixed_vectors.cpp -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fixed_vectors_m3.o
      "-DINC=${PROJECT_SOURCE_DIR}/core/include;${_m3}/include;${PROJECT_SOURCE_DIR}/platform/cortex-m/include"
      "-DSYS_INC=$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>"
      "-DWARNINGS=${ZTRACK_WARNING_FLAGS}" -DCHECK=${_m3}/check_no_float.cmake
      -P ${CMAKE_CURRENT_SOURCE_DIR}/fixed_m3_check.cmake)
  set_tests_properties(core.fixed_cortex_m3_no_float PROPERTIES LABELS "unit;fixed" TIMEOUT 300)
  # The whole application step for Fixed (every controller, CcTrajectory<Fixed, 64>) likewise.
  add_test(NAME core.fixed_app_cortex_m3_no_float
    COMMAND ${CMAKE_COMMAND} -DCXX=${ZTRACK_ARM_CXX} -DNM=${ZTRACK_ARM_NM}
      -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/fixed_app_m3_probe.cpp -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fixed_app_m3.o
      "-DINC=${PROJECT_SOURCE_DIR}/core/include"
      "-DSYS_INC=$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>"
      "-DWARNINGS=${ZTRACK_WARNING_FLAGS}" -DCHECK=${_m3}/check_no_float.cmake
      -P ${CMAKE_CURRENT_SOURCE_DIR}/fixed_m3_check.cmake)
  set_tests_properties(core.fixed_app_cortex_m3_no_float PROPERTIES LABELS "unit;fixed" TIMEOUT 300)
  # The whole ECU step for Fixed (EcuApp, TrackingController, CcTrajectory<Fixed, 16>, codec,
  # supervisor, limiter) likewise.
  add_test(NAME core.fixed_ecu_cortex_m3_no_float
    COMMAND ${CMAKE_COMMAND} -DCXX=${ZTRACK_ARM_CXX} -DNM=${ZTRACK_ARM_NM}
      -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/fixed_ecu_m3_probe.cpp -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fixed_ecu_m3.o
      "-DINC=${PROJECT_SOURCE_DIR}/core/include"
      "-DSYS_INC=$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>"
      "-DWARNINGS=${ZTRACK_WARNING_FLAGS}" -DCHECK=${_m3}/check_no_float.cmake
      -P ${CMAKE_CURRENT_SOURCE_DIR}/fixed_m3_check.cmake)
  set_tests_properties(core.fixed_ecu_cortex_m3_no_float PROPERTIES LABELS "unit;fixed" TIMEOUT 300)
else()
  message(WARNING "core.fixed_cortex_m3_no_float NOT registered: arm-none-eabi-g++/nm not found")
endif()

# The paper's closed loop with TrackingController<Fixed> against a double plant (state before the
# closed-loop integration; uses the app's public configure/start/step like tests/app).
ztrack_add_cpputest(test_math_fixed_closed_loop SOURCES test_fixed_closed_loop.cpp
  LIBS ztrack_core LABELS fixed TIMEOUT 120)

# The Cortex-M3 closed-loop probe's controller and plant, run on this target: recorded command
# hash (bit identity with the M3 image, fw.m3.loop) and the issue's figures.
set(_m3_loop ${PROJECT_SOURCE_DIR}/platform/cortex-m/m3)
ztrack_add_cpputest(test_math_fixed_loop SOURCES test_fixed_loop_hash.cpp
  ${_m3_loop}/src/loop_control.cpp ${_m3_loop}/src/loop_plant.cpp LIBS ztrack_core LABELS fixed TIMEOUT 120)
target_include_directories(test_math_fixed_loop PRIVATE ${_m3_loop}/include)
set_source_files_properties(${_m3_loop}/src/loop_plant.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The M3 loop's path table (platform/cortex-m/m3/include/ztrack_fw_m3/paper_path_table.hpp) is
# generated on the planning side: the double planner's plan, quantised to Q31.32. The drift test
# regenerates it and requires the checked-in header to be identical (planner or quantisation
# changes must regenerate the table: ztrack-gen-m3-path-table > .../paper_path_table.hpp).
add_executable(ztrack-gen-m3-path-table ${_m3_loop}/tools/gen_path_table.cpp)
target_link_libraries(ztrack-gen-m3-path-table PRIVATE ztrack_core)
ztrack_warnings(ztrack-gen-m3-path-table)
# The generator is a build-host program: the drift check runs where the build runs (not under
# the cross builds' emulators, where CMake would execute the target binary directly).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME fw.m3.path_table_drift
    COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:ztrack-gen-m3-path-table>
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/paper_path_table.hpp
      -DREF=${_m3_loop}/include/ztrack_fw_m3/paper_path_table.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/path_table_drift.cmake)
  set_tests_properties(fw.m3.path_table_drift PROPERTIES LABELS "unit;fixed" TIMEOUT 60)
endif()

# Carry, shift and saturation paths of the Q31.32 helpers and the fixed-point clothoid.
ztrack_add_cpputest(test_math_fixed_edges SOURCES test_fixed_edges.cpp LIBS ztrack_core)
