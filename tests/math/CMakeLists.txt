ztrack_add_cpputest(test_math SOURCES test_scalar.cpp LIBS ztrack_core)

# Fixed-point Scalar (issue 14): arithmetic corner cases, worst error of every primitive over its
# full range, Eigen smoke test; and the bit-identity hash of the primitives' outputs, compared
# with the recorded value that the Cortex-M3 image must reproduce (platform/cortex-m/m3).
ztrack_add_cpputest(test_math_fixed SOURCES test_fixed_arith.cpp test_fixed_eigen.cpp test_fixed_segment.cpp
  LIBS ztrack_core LABELS fixed)
ztrack_add_cpputest(test_math_fixed_primitives SOURCES test_fixed_primitives.cpp
  LIBS ztrack_core LABELS fixed TIMEOUT 300)
ztrack_add_cpputest(test_math_fixed_hash SOURCES test_fixed_hash.cpp LIBS ztrack_core LABELS fixed)
target_include_directories(test_math_fixed_hash PRIVATE ${PROJECT_SOURCE_DIR}/platform/cortex-m/m3/include)
