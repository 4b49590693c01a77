# ISO-TP (ISO 15765-2) receiver and sender of the core, tested against each other with
# explicit time; their freestanding compile, a Cortex-M4F compile (no heap/OS/stdio, no
# software double) and a no-alloc program.
ztrack_add_cpputest(test_isotp SOURCES test_isotp.cpp LIBS ztrack_core LABELS isotp can)

ztrack_add_freestanding_check(ztrack_isotp_freestanding_check SOURCE freestanding_check.cpp LIBS ztrack_core)

get_target_property(_zt_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
ztrack_add_cortex_m_compile_check(test_isotp_cortex_m4f_build SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/freestanding_check.cpp
  OUT ${CMAKE_CURRENT_BINARY_DIR}/isotp_cortex_m4f.o
  INC ${PROJECT_SOURCE_DIR}/core/include ${_zt_eigen_inc}
  FORBID_DOUBLE LABELS unit isotp firmware)

ztrack_add_no_alloc_test(test_isotp_no_alloc TARGET test_isotp_no_alloc SOURCE test_isotp_no_alloc.cpp
  LIBS ztrack_core LABELS unit isotp PASS_FAIL_OUTPUT)
