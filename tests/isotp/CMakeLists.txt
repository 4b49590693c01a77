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

# The core's ISO-TP on a raw SocketCAN socket against the kernel's CAN_ISOTP (can-utils
# isotpsend/isotprecv), inside the VM (vm_isotp.sh). Built always so it cannot rot;
# registered as isotp.kernel_vm (label vcan) only with ZTRACK_VCAN_TESTS.
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(isotp_kernel_peer isotp_kernel_peer.cpp)
  target_link_libraries(isotp_kernel_peer PRIVATE ztrack_platform_linux ztrack_core)
  ztrack_warnings(isotp_kernel_peer)
  if(ZTRACK_VCAN_TESTS)
    find_program(ZTRACK_ISOTPSEND isotpsend)
    find_program(ZTRACK_ISOTPRECV isotprecv)
    add_test(NAME isotp.kernel_vm
      COMMAND ${PROJECT_SOURCE_DIR}/toolchain/vm/run-in-vm.sh -t 240 -m can-isotp
        -b $<TARGET_FILE:isotp_kernel_peer> -b ${ZTRACK_ISOTPSEND} -b ${ZTRACK_ISOTPRECV}
        -f ${CMAKE_CURRENT_SOURCE_DIR}/vm_isotp.sh:/vm_isotp.sh -- sh /vm_isotp.sh)
    set_tests_properties(isotp.kernel_vm PROPERTIES LABELS "vcan;isotp" TIMEOUT 300
      FAIL_REGULAR_EXPRESSION "FAIL:" PASS_REGULAR_EXPRESSION "isotp vm: [0-9]+ passed, 0 failed")
  endif()
endif()

# Refusals and rare branches of the ISO-TP sender and receiver.
ztrack_add_cpputest(test_isotp_edges SOURCES test_isotp_edges.cpp LIBS ztrack_core LABELS isotp can)
