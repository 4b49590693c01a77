# The loopback bus and the CanBus contract on it (can_bus_contract.hpp; the same contract
# runs on SocketCAN in the VM, tests/vcan/test_can_bus_contract_socketcan.cpp).
ztrack_add_cpputest(test_hal SOURCES test_loopback_bus.cpp test_can_bus_contract_loopback.cpp
  LIBS ztrack_hal LABELS hal)

# SocketCAN's kernel receive stamp -> the HAL clock (host, no CAN needed).
ztrack_add_cpputest(test_socketcan_rx_time SOURCES test_socketcan_rx_time.cpp
  LIBS ztrack_platform_linux LABELS hal platform)
