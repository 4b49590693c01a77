// One ISO-TP message out through the kernel's CAN_ISOTP socket (Linux can-isotp, normal
// addressing, classic CAN): tx id ROUTE_REQUEST, flow control expected on
// ROUTE_FLOW_CONTROL, DLC 8 with padding. send() blocks until the transfer ended
// (CAN_ISOTP_WAIT_TX_DONE), so a missing flow control (the kernel's N_Bs, 1 s) is an error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "ztrack/status.hpp"

namespace ztrack {
namespace route_tool {

class KernelIsoTpSender {
 public:
  struct Options {
    std::uint32_t tx_id{0x6A0};
    std::uint32_t rx_id{0x6A8};
    int pad_byte{0xCC};  ///< padding of SF/FF/CF to 8 bytes; -1: no padding
  };
  KernelIsoTpSender() = default;
  ~KernelIsoTpSender();
  KernelIsoTpSender(const KernelIsoTpSender&) = delete;
  KernelIsoTpSender& operator=(const KernelIsoTpSender&) = delete;

  /// Opens and binds the socket on ifname (platform::open_isotp_socket). Ok; NotReady if the
  /// kernel has no CAN_ISOTP (modprobe can-isotp), the interface is unknown or an option or
  /// the bind is refused: then nothing is left open (send() answers NotReady) and last_error()
  /// says which.
  Status open(const char* ifname, const Options& options);
  /// Sends msg (1..4095 bytes) and waits for the end of the transfer: Ok; CorruptInput if
  /// the kernel reports a failed transfer (no FC within N_Bs, FC.OVFLW, ...); InvalidArgument for a bad size.
  Status send(const std::uint8_t* msg, std::size_t len);
  const char* last_error() const { return error_.c_str(); }

 private:
  int fd_{-1};
  std::string error_;
};

}  // namespace route_tool
}  // namespace ztrack
