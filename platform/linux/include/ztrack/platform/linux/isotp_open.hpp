// Opening one kernel CAN_ISOTP socket (module can-isotp): socket, options and bind in one
// place, for the ECU's receive channel (isotp_socket.hpp) and ztrack-route's sender
// (route_tool/isotp_sender.hpp). Linux only.
#pragma once

#include <cstdint>
#include <string>

#include "ztrack/status.hpp"

namespace ztrack {
namespace platform {

/// What one CAN_ISOTP socket is opened with.
struct IsoTpOpenOptions {
  std::uint32_t rx_id{0};     ///< what the socket receives (data, or flow control for a sender)
  std::uint32_t tx_id{0};     ///< what it sends (flow control, or data for a sender)
  int pad_byte{-1};           ///< 0..255: frames padded to 8 bytes with it; -1: no padding
  bool wait_tx_done{false};   ///< write() returns when the transfer is done (CAN_ISOTP_WAIT_TX_DONE)
  bool nonblocking{false};    ///< SOCK_NONBLOCK
  bool set_flow_control{false};  ///< send flow control with fc_block_size / fc_stmin_code
  std::uint8_t fc_block_size{0};
  std::uint8_t fc_stmin_code{0};  ///< ISO 15765-2 STmin byte (see isotp_stmin_code)
};

/// ISO 15765-2 STmin byte for stmin_us in [0, 127000]: 0..127 ms as 0x00..0x7F, 100..900 us as
/// 0xF1..0xF9 (rounded up to what the receiver asks for at least).
std::uint8_t isotp_stmin_code(std::int64_t stmin_us);

/// Opens, configures and binds a CAN_ISOTP socket on iface: Ok with fd the socket and error
/// cleared; NotReady
/// (fd -1, nothing left open, error says which step) if the interface does not exist, the
/// kernel has no CAN_ISOTP or an option or the bind is refused. Cost: if_nametoindex and at
/// most four system calls.
Status open_isotp_socket(const char* iface, const IsoTpOpenOptions& o, int& fd, std::string& error);

}  // namespace platform
}  // namespace ztrack
