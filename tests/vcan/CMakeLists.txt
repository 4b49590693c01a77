# Linux platform tests. Host unit tests (no CAN needed) always; the SocketCAN test
# binary and the VM suite (vcan.suite, label vcan) only with ZTRACK_VCAN_TESTS.
ztrack_add_cpputest(test_platform_linux SOURCES test_platform_linux_host.cpp
  LIBS ztrack_platform_linux LABELS platform TIMEOUT 60)
